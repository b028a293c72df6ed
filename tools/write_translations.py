"""Write Resources/translations/TrussWorkbench_<language>.ts from the strings the code marks for
translation, keeping every translation already in the file, then compile the .qm beside it
with Qt's lrelease.  tests/gui/test_translation.py fails while a .ts misses a marked string.

    /usr/bin/python3 tools/write_translations.py         # update every .ts, compile the .qm

What is marked (as lupdate would find it, and in the context FreeCAD translates it in):
- the Truss_* command table (gui/commands.py): menu text and tool tip in the command's name;
- ``QT_TRANSLATE_NOOP("context", "text")``, ``translate("text"[, "context"])`` (context
  "Truss", gui/qt_compat.py), ``QApplication.translate("context", "text")`` and the catalog's
  ``_t("text")`` (context "App::Property");
- every ``<string>`` of the Qt Designer files, in the context of the form's class.

lrelease: Qt's own, or PySide6's ``pyside6-lrelease`` (the host's, Qt 6); its .qm loads in
Qt 5 too (tests/gui/test_translation.py loads it on FreeCAD 0.20, 1.0 and 1.1).
"""

import ast
import glob
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FOLDER = os.path.join(ROOT, "Resources", "translations")
LANGUAGES = {"de": "de_DE"}           # file suffix -> the .ts language attribute
LRELEASE = ("lrelease", "lrelease-qt5", "pyside6-lrelease", "pyside2-lrelease")


def _literal(node):
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def python_strings(path):
    """(context, text) of every marked literal of one Python file, in file order."""
    found = []
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        name = getattr(node.func, "id", None) or getattr(node.func, "attr", None)
        args = [_literal(arg) for arg in node.args]
        if name == "QT_TRANSLATE_NOOP" and len(args) == 2 and None not in args:
            found.append((node.lineno, args[0], args[1]))
        elif name == "translate" and isinstance(node.func, ast.Attribute) and len(args) >= 2 \
                and None not in args[:2]:
            found.append((node.lineno, args[0], args[1]))       # QApplication.translate
        elif name == "translate" and isinstance(node.func, ast.Name) and args and args[0]:
            context = args[1] if len(args) > 1 and args[1] else "Truss"
            found.append((node.lineno, context, args[0]))
        elif name == "_t" and len(args) == 1 and args[0]:
            found.append((node.lineno, "App::Property", args[0]))
        elif name in ("TrussCommand", "HelpCommand") and len(args) >= 3 and None not in args[:3]:
            found.append((node.lineno, args[0], args[1]))
            found.append((node.lineno, args[0], args[2]))
    return [(context, text) for _, context, text in sorted(found, key=lambda row: row[0])]


def ui_strings(path):
    """(context, text) of every <string> of a Qt Designer file (not those marked notr)."""
    tree = ElementTree.parse(path)
    context = tree.getroot().findtext("class")
    return [(context, element.text) for element in tree.iter("string")
            if element.text and element.get("notr") != "true"]


def marked_strings():
    """{context: [text, ...]} of the workbench, each text once, in the order found."""
    pairs = []
    for path in sorted(glob.glob(os.path.join(ROOT, "TrussWorkbench", "**", "*.py"),
                                 recursive=True)):
        pairs += python_strings(path)
    for path in sorted(glob.glob(os.path.join(ROOT, "Resources", "ui", "*.ui"))):
        pairs += ui_strings(path)
    contexts = {}
    for context, text in pairs:
        texts = contexts.setdefault(context, [])
        if text not in texts:
            texts.append(text)
    return contexts


def ts_path(language):
    return os.path.join(FOLDER, f"TrussWorkbench_{language}.ts")


def read_translations(path):
    """{(context, source): translation} of the finished messages of a .ts file."""
    if not os.path.exists(path):
        return {}
    done = {}
    for context in ElementTree.parse(path).getroot().iter("context"):
        name = context.findtext("name")
        for message in context.iter("message"):
            translation = message.find("translation")
            if translation is not None and translation.text and \
                    translation.get("type") not in ("unfinished", "obsolete", "vanished"):
                done[(name, message.findtext("source"))] = translation.text
    return done


def ts_text(language, contexts, translations):
    """The .ts file: every marked string, translated where a translation is known."""
    root = ElementTree.Element("TS", version="2.1", language=LANGUAGES[language])
    for name in sorted(contexts):
        context = ElementTree.SubElement(root, "context")
        ElementTree.SubElement(context, "name").text = name
        for text in contexts[name]:
            message = ElementTree.SubElement(context, "message")
            ElementTree.SubElement(message, "source").text = text
            translation = ElementTree.SubElement(message, "translation")
            if (name, text) in translations:
                translation.text = translations[(name, text)]
            else:
                translation.set("type", "unfinished")
    ElementTree.indent(root)
    return ('<?xml version="1.0" encoding="utf-8"?>\n<!DOCTYPE TS>\n'
            + ElementTree.tostring(root, encoding="unicode") + "\n")


def lrelease():
    for name in LRELEASE:
        found = shutil.which(name)
        if found:
            return found
    return None


def main():
    contexts = marked_strings()
    tool = lrelease()
    for language in LANGUAGES:
        path = ts_path(language)
        translations = read_translations(path)
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(ts_text(language, contexts, translations))
        done = sum((name, text) in translations for name in contexts for text in contexts[name])
        total = sum(len(texts) for texts in contexts.values())
        print(f"{os.path.relpath(path, ROOT)}: {done} of {total} strings translated")
        if tool is None:
            print("write_translations: no lrelease found (Qt's, or pip's PySide6); the .qm is "
                  "left as it was", file=sys.stderr)
            continue
        subprocess.run([tool, "-silent", path, "-qm", path[:-3] + ".qm"], check=True)


if __name__ == "__main__":
    main()
