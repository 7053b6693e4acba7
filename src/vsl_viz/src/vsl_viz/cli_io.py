"""What the vsl_viz command-line tools (report, rds_latency) share about hostile input: numeric
options checked against their documented range, and an output folder that is written
completely or not at all.

An output folder is filled in a hidden temporary folder (inside it when it exists, next to it
otherwise); only when every file is written are they moved into place (one rename each). A failure half way leaves the folder as
it was: no partial report, and an earlier report of the same name stays until the new one is
complete. An --out that exists and is not a folder (a user's file) is refused.
"""

import argparse
import math
import os
import shutil
import tempfile


class CliInputError(ValueError):
    """A problem with the input the user must fix; printed as one line, exit 2."""


def check_range(option, value, lo, hi, unit="", low_open=False):
    """value must be a finite number in [lo, hi] (in (lo, hi] with low_open)."""
    ok = isinstance(value, (int, float)) and math.isfinite(value) and \
        (lo < value if low_open else lo <= value) and value <= hi
    if not ok:
        interval = "%s%g, %g]" % ("(" if low_open else "[", lo, hi)
        raise CliInputError("%s = %s: must be a finite number in %s%s"
                            % (option, value, interval, (" " + unit) if unit else ""))
    return value


def check_out_dir(path):
    """--out must be a folder or not exist yet (its parent is created when written)."""
    if not path:
        raise CliInputError("--out: empty path")
    if os.path.lexists(path) and not os.path.isdir(path):
        raise CliInputError("--out %s exists and is not a folder; it is left untouched "
                            "(give a folder for the output)" % path)
    parent = os.path.dirname(os.path.abspath(path))
    probe = parent
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe) or not os.access(probe, os.W_OK | os.X_OK):
        raise CliInputError("--out %s: cannot create it under %s (not a writable folder)"
                            % (path, probe))


class OutputDir:
    """with OutputDir(out) as tmp: write files into tmp; they replace out's files of the same
    names only when the block ends without an exception. Other files in out are kept."""

    def __init__(self, path):
        check_out_dir(path)
        self.path = path
        self.tmp = None

    def __enter__(self):
        # In an existing folder the files are prepared inside it (its parent may not be ours
        # to write); a new folder is prepared next to where it will be, then renamed.
        if os.path.isdir(self.path):
            where, prefix = self.path, ".partial-"
        else:
            where = os.path.dirname(os.path.abspath(self.path))
            prefix = ".%s.partial-" % os.path.basename(os.path.abspath(self.path))
        try:
            os.makedirs(where, exist_ok=True)
            self.tmp = tempfile.mkdtemp(prefix=prefix, dir=where)
        except OSError as e:
            raise CliInputError("--out %s: cannot write there: %s" % (self.path, e.strerror or e))
        return self.tmp

    def __exit__(self, exc_type, exc, tb):
        try:
            if exc_type is None:
                self._commit()
        finally:
            shutil.rmtree(self.tmp, ignore_errors=True)
        return False

    def _commit(self):
        if not os.path.lexists(self.path):
            os.rename(self.tmp, self.path)  # the whole folder in one step
            os.chmod(self.path, 0o777 & ~_umask())
            return
        if not os.path.isdir(self.path):  # appeared while we worked
            raise CliInputError("--out %s exists and is not a folder; the output is not "
                                "written" % self.path)
        for name in sorted(os.listdir(self.tmp)):
            os.replace(os.path.join(self.tmp, name), os.path.join(self.path, name))


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


class OneLineParser(argparse.ArgumentParser):
    """argparse whose usage errors are one line (prog: error: ...), exit 2; --help unchanged."""

    def error(self, message):
        self.exit(2, "%s: error: %s (see --help)\n" % (self.prog, " ".join(message.split())))
