"""One way to give a view object its colours on every FreeCAD version.

FreeCAD 1.0 replaced a geometry view provider's ``ShapeColor`` and ``DiffuseColor`` (with
``ShapeMaterial`` and ``Transparency`` beside them) by ``ShapeAppearance``, a list of
App.Material.  ``ShapeColor`` is not in its ``PropertiesList`` any more, so a colour set through
it is dropped without a word.  Every view provider colours its shape through this module.
"""

import FreeCAD

NODE_COLOUR = (0.33, 0.34, 0.33)     # the node spheres (view providers and the legend)


def set_face_colours(vobj, colours):
    """Give a view object opaque colours: one (r, g, b) for the whole shape, or one per face.

    FreeCAD 1.0 and later keep colours in ShapeAppearance (a list of materials) and no longer
    list ShapeColor; their DiffuseColor still reads the 4th component as a transparency in
    1.0.0 (1 draws nothing) but as an alpha in later versions.  A material states both
    colour and transparency, so it means the same everywhere.  0.20 has only ShapeColor and
    DiffuseColor, whose 4th component is a transparency.
    """
    rgbs = [tuple(float(c) for c in colour[:3]) for colour in colours]
    if "ShapeAppearance" in vobj.PropertiesList:
        # one material per distinct colour, shared by its faces (a truss has a few group
        # colours over thousands of faces)
        made = {}
        for rgb in rgbs:
            if rgb not in made:
                material = FreeCAD.Material()
                material.DiffuseColor = rgb
                material.Transparency = 0.0
                made[rgb] = material
        vobj.ShapeAppearance = [made[rgb] for rgb in rgbs]
    elif len(rgbs) == 1 and "ShapeColor" in vobj.PropertiesList:
        vobj.ShapeColor = rgbs[0]
    elif "DiffuseColor" in vobj.PropertiesList:
        vobj.DiffuseColor = [rgb + (0.0,) for rgb in rgbs]


def face_colours(vobj):
    """(k, 3) the per-face colours a view object shows (as set_face_colours gave them)."""
    if "ShapeAppearance" in vobj.PropertiesList:
        return [tuple(m.DiffuseColor[:3]) for m in vobj.ShapeAppearance]
    return [tuple(c[:3]) for c in vobj.DiffuseColor]
