"""Side numbers on a Boundary in the 3D view: "1 (V)", "2 (U)", "3 (V)", "4 (U)" at the middle
of each side, so that the user sees which side is side 1 (it decides what DivisionsU and
DivisionsV count: U cells between sides 1 and 3, V cells along them) and the loop's order."""

from pivy import coin

NODE_NAME = "TrussSideLabels"
LABEL_COLOUR = (0.75, 0.0, 0.0)
FONT_SIZE = 16


def side_label_texts(side_count, topology="disk"):
    """["1 (V)", "2 (U)", ...] for a disk, ["ring 1", "ring 2"] for an annulus."""
    if topology == "annulus":
        return [f"ring {k + 1}" for k in range(side_count)]
    return [f"{k + 1} ({'V' if k % 2 == 0 else 'U'})" for k in range(side_count)]


def side_midpoints(obj):
    """(k, 3) points at half the arc length of each side of a computed Boundary."""
    from ..objects.boundary import boundary_sides
    import numpy as np
    sides = boundary_sides(obj)
    return np.array([side.points_at_fractions([0.5])[0][0] for side in sides])


def labels_switch(vobj):
    """The labels' switch under the view object's root (made on first use): the root stays in
    the scene when the object is hidden, so the switch follows Visibility."""
    root = vobj.RootNode
    for index in range(root.getNumChildren()):
        child = root.getChild(index)
        if child.getName().getString() == NODE_NAME:
            return child
    switch = coin.SoSwitch()
    switch.setName(NODE_NAME)
    # an annotation is drawn last, over the surfaces: a label on a patch edge stays readable
    switch.addChild(coin.SoAnnotation())
    root.addChild(switch)
    return switch


def labels_node(vobj):
    """The separator holding the labels."""
    return labels_switch(vobj).getChild(0)


def follow_visibility(vobj):
    labels_switch(vobj).whichChild = coin.SO_SWITCH_ALL if vobj.Visibility else \
        coin.SO_SWITCH_NONE


def update_side_labels(obj):
    """Rebuild the labels of Boundary ``obj`` from its stored sides (nothing when invalid).

    Returns the (text, point) pairs shown."""
    vobj = getattr(obj, "ViewObject", None)
    if vobj is None:
        return []
    node = labels_node(vobj)
    node.removeAllChildren()
    follow_visibility(vobj)
    try:
        points = side_midpoints(obj)
    except Exception:          # not computed yet, or invalid: no numbers to show
        return []
    texts = side_label_texts(len(points), obj.Topology)
    colour = coin.SoBaseColor()
    colour.rgb.setValue(*LABEL_COLOUR)
    font = coin.SoFont()
    font.size = FONT_SIZE
    node.addChild(colour)
    node.addChild(font)
    shown = []
    for text, point in zip(texts, points):
        label = coin.SoSeparator()
        move = coin.SoTranslation()
        move.translation.setValue(*[float(c) for c in point])
        words = coin.SoText2()
        words.string = text
        label.addChild(move)
        label.addChild(words)
        node.addChild(label)
        shown.append((text, [float(c) for c in point]))
    return shown


def shown_labels(vobj):
    """The (text, point) pairs the 3D view draws (none while the object is hidden)."""
    if labels_switch(vobj).whichChild.getValue() == coin.SO_SWITCH_NONE:
        return []
    node = labels_node(vobj)
    shown = []
    for index in range(node.getNumChildren()):
        child = node.getChild(index)
        if child.getTypeId() != coin.SoSeparator.getClassTypeId():
            continue
        move, words = child.getChild(0), child.getChild(1)
        shown.append((words.string.getValues()[0],
                      [float(c) for c in move.translation.getValue()]))
    return shown
