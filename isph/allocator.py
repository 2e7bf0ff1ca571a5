"""The C allocator's settings for a run: keep freed memory for reuse.

Each step allocates and frees arrays of a few MB (neighbour lists, the pressure matrix,
per-pair kernel values). glibc's malloc serves such blocks with fresh pages from the
operating system (mmap) and hands them back when they are freed, so every step paid a
page fault for each 4 KB of them: on the paper case the neighbour search took 17–24 ms
instead of 5 ms once other arrays were allocated between searches
(`docs/performance.md`). Raising the mmap and trim thresholds keeps freed blocks in the
heap for the next step. The resident memory then stays at the step's working set, flat
over the run, instead of rising and falling within each step.
"""

import ctypes
import ctypes.util

M_TRIM_THRESHOLD = -1
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD_BYTES = 32 * 1024 * 1024  # glibc's largest on 64-bit systems
TRIM_THRESHOLD_BYTES = 256 * 1024 * 1024

_done = False


def keep_freed_memory():
    """Set glibc's mmap threshold to 32 MiB and its trim threshold to 256 MiB, once per
    process. Returns True where glibc took both settings, False where it is not glibc
    (macOS, musl: nothing is changed)."""
    global _done
    if _done:
        return True
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    _done = bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)) and bool(
        mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))
    return _done
