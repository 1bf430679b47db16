"""Atomic writes for the report scripts: a reader never sees half a file, and a write that
fails leaves the file that was there before.

The temporary file lies beside the target (same file system, so the rename is atomic) and
is given the permissions an ordinary open() would, not mkstemp's 0600.
"""

import os
import tempfile


def write_atomic(path, write):
    """Calls write(tmp) on a temporary file beside path, then renames it over path."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text_atomic(path, text):
    def write(tmp):
        with open(tmp, "w", newline="") as f:
            f.write(text)

    write_atomic(path, write)


def save_figure_atomic(fig, path):
    """Saves a matplotlib figure as PNG (the temporary name has no .png to infer it from)."""
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
