"""The chain the GUI benchmark times: Example 2's frame at 1 m, a 12 x 8 diamond patch, the
flow with uniform redistribution, the truss (shared by the GUI session and its headless peer)."""


def build(doc):
    import FreeCAD
    import Part
    import TrussWorkbench as tw
    frame = doc.addObject("Part::Feature", "Frame")
    frame.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in
                                    [(0, 0, 0), (1000, 0, 250), (1000, 1000, 0),
                                     (0, 1000, 250), (0, 0, 0)]])
    boundary = tw.make_boundary(doc, [frame])
    patch = tw.make_patch(boundary, divisions=(12, 8), pattern="diamond")
    network = tw.make_network(patch)
    form = tw.make_form_finding(patch, network, steps=100)
    truss = tw.make_truss(form, diameter=8.0, wall=1.0, node_diameter=20.0)
    doc.recompute()
    return {"boundary": boundary, "patch": patch, "network": network, "form": form,
            "truss": truss}
