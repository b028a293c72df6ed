"""The boundary and the patch laid out on it: formula sides, lattices, the structured and
clipped layouts, the Bezier and sphere patches, the curve network of the patch's families, and
the size limits checked before a layout is allocated."""
