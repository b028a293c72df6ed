"""One way to give a view object its colour on every FreeCAD version.

FreeCAD 1.0 replaced a geometry view provider's ``ShapeColor`` (with ``ShapeMaterial`` and
``Transparency`` beside it) by ``ShapeAppearance``, a list of App.Material.  ``ShapeColor`` is
not in its ``PropertiesList`` any more, so a colour set through it is dropped without a word.
``set_shape_colour`` sets what the version has; every view provider goes through it.
"""


def set_shape_colour(vobj, rgb):
    """Give ``vobj``'s shape the colour ``rgb`` (three floats 0..1).

    Returns the property written ("ShapeAppearance", "ShapeColor") or None when the view
    object has neither (a view provider without a shape colour).
    """
    rgb = tuple(float(c) for c in rgb[:3])
    properties = vobj.PropertiesList
    if "ShapeAppearance" in properties:
        # Keep the material's other fields (shininess, transparency): change the diffuse
        # colour of its first entry and make it the one material of the whole shape.
        materials = list(vobj.ShapeAppearance)
        if materials:
            material = materials[0]
        else:
            import FreeCAD
            material = FreeCAD.Material()
        material.DiffuseColor = rgb
        vobj.ShapeAppearance = [material]
        return "ShapeAppearance"
    if "ShapeColor" in properties:
        vobj.ShapeColor = rgb
        return "ShapeColor"
    return None


def shape_colour(vobj):
    """The (r, g, b) the view object's shape is drawn in, or None."""
    properties = vobj.PropertiesList
    if "ShapeAppearance" in properties and len(vobj.ShapeAppearance):
        return tuple(float(c) for c in vobj.ShapeAppearance[0].DiffuseColor[:3])
    if "ShapeColor" in properties:
        return tuple(float(c) for c in vobj.ShapeColor[:3])
    return None
