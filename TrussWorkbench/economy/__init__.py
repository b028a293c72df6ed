"""Economy: the fewest cut lengths within a shop tolerance, at a bounded change of shape.

numpy/scipy only (like ``core``): ``grouping`` (exact 1-D k-means, the fewest +-tolerance
windows), ``geometry`` (how nodes may move, member lengths and their sparse Jacobian),
``symmetry`` (mirror and rotation symmetries, the symmetric displacement basis), ``optimise``
(``EconomySolver`` and the one-shot ``economise``).
"""
