"""The headless chain, beside the document's (``document/run.py``): the same steps with the
core's calls instead of document objects (``run.py``).  numpy, scipy and matplotlib only."""
