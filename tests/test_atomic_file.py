"""Tests of tools/report/atomic_file.py, the report scripts' atomic writes.

Run: /usr/bin/python3 tests/test_atomic_file.py (ctest: report.atomic_file).
"""

import os
import stat
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "report"))
from atomic_file import write_atomic, write_text_atomic  # noqa: E402


class AtomicFile(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, "table.csv")

    def tearDown(self):
        self.dir.cleanup()

    def read(self):
        with open(self.path) as f:
            return f.read()

    def test_writes_and_replaces(self):
        write_text_atomic(self.path, "a,b\n")
        write_text_atomic(self.path, "c,d\n")
        self.assertEqual(self.read(), "c,d\n")
        self.assertEqual(os.listdir(self.dir.name), ["table.csv"])

    def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(self):
        write_text_atomic(self.path, "old\n")

        def half_then_fail(tmp):
            with open(tmp, "w") as f:
                f.write("half")
            raise RuntimeError("disk full")

        with self.assertRaises(RuntimeError):
            write_atomic(self.path, half_then_fail)
        self.assertEqual(self.read(), "old\n")
        self.assertEqual(os.listdir(self.dir.name), ["table.csv"])

    def test_permissions_follow_the_umask_not_mkstemp(self):
        old = os.umask(0o027)
        try:
            write_text_atomic(self.path, "x\n")
        finally:
            os.umask(old)
        self.assertEqual(stat.S_IMODE(os.stat(self.path).st_mode), 0o640)


if __name__ == "__main__":
    unittest.main()
