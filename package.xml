<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>TrussWorkbench</name>
  <description>Truss structures with equal-length members on minimal and free-form surfaces:
    mean curvature flow with length-oriented tangential redistribution (Mikula, Remesikova,
    Novysedlak), strut and node solids, cut lists and STEP export.</description>
  <version>0.2.0</version>
  <date>2026-12-16</date>
  <maintainer email="maintainers@users.noreply.github.com">TrussWorkbench maintainers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <icon>Resources/icons/TrussWorkbench.svg</icon>
  <tag>truss</tag>
  <tag>minimal surface</tag>
  <tag>remeshing</tag>
  <tag>gridshell</tag>
  <!-- No repository address until the workbench is published: the Addon Manager replaces the
       address a user installed from (a custom repository) by this file's repository <url>, and
       one that does not exist breaks updates and the README view.  How to publish: README. -->
  <freecadmin>0.20</freecadmin>
  <!-- tomllib (spec files) is in the standard library from Python 3.11 on -->
  <pythonmin>3.11</pythonmin>
  <depend type="python">numpy</depend>
  <depend type="python">scipy</depend>
  <!-- optional: without it the workbench reads and checks meshes with numpy alone -->
  <depend optional="true" type="python">openmesh</depend>
  <content>
    <workbench>
      <name>TrussWorkbench</name>
      <classname>TrussWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>Resources/icons/TrussWorkbench.svg</icon>
      <freecadmin>0.20</freecadmin>
    </workbench>
  </content>
</package>
