"""Output files written as one set: every file of a run staged, then committed whole.

``output_set.py`` holds the set (``OutputSet``), ``files.py`` its names (``OUTPUTS``) and the
checks and atomic writes of a target, ``journal.py`` the commit's journal, ``recover`` and the
folder's lock.  What the commands use is here.
"""

from .files import (OUTPUTS, check_target, naming_the_file, output_labels,  # noqa: F401
                    probe_writable, set_names, spec_inputs, verify_fcstd, write_text_atomic)
from .journal import KILL_IN_COMMIT, LOCK_NAME, STAGING_PREFIX, recover  # noqa: F401
from .output_set import OutputSet  # noqa: F401
