#!/usr/bin/env python3
"""Negative tests of `make_testdata.py --check --against DIR`: on a copy of
testdata/ with one byte flipped, one file removed or one file added, the check
must exit 1 and name exactly that file; an untouched copy passes; a folder
that does not exist is trouble (exit 2).

Run: python3 scripts/dev/testdata_gen/test_check.py   (registered with ctest)
"""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), 'make_testdata.py')
TESTDATA = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(HERE))), 'testdata')


def run_check(against):
    p = subprocess.run([sys.executable, SCRIPT, '--check', '--against', against],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    return p.returncode, p.stdout, p.stderr


def read(path):
    with open(path, 'rb') as fh:
        return fh.read()


class CheckTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='volskin-checktest-')
        self.copy = os.path.join(self.tmp, 'testdata')
        shutil.copytree(TESTDATA, self.copy)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def assert_names_only(self, relpath, kind):
        """The check fails (exit 1) and its stdout is exactly one line, naming relpath as kind."""
        rc, out, err = run_check(self.copy)
        self.assertEqual(rc, 1, out + err)
        lines = out.splitlines()
        self.assertEqual(len(lines), 1, out)
        self.assertTrue(lines[0].startswith('%s: %s ' % (relpath, kind)), out)
        self.assertIn('1 file(s)', err)

    def test_untouched_copy_passes(self):
        rc, out, err = run_check(self.copy)
        self.assertEqual((rc, out), (0, ''), err)

    def test_flipped_byte_is_named_and_left_alone(self):
        path = os.path.join(self.copy, 'twist.glb')
        data = bytearray(read(path))
        data[len(data) // 2] ^= 0x01
        with open(path, 'wb') as fh:
            fh.write(data)
        self.assert_names_only('twist.glb', 'differs')
        self.assertEqual(read(path), bytes(data), '--check must not modify the folder it checks')

    def test_removed_file_is_named(self):
        os.remove(os.path.join(self.copy, 'features', 'morph.gltf'))
        self.assert_names_only('features/morph.gltf', 'missing')

    def test_added_file_is_named(self):
        with open(os.path.join(self.copy, 'bad', 'stray.gltf'), 'wb') as fh:
            fh.write(b'{}\n')
        self.assert_names_only('bad/stray.gltf', 'extra')

    def test_missing_folder_is_trouble(self):
        rc, out, err = run_check(os.path.join(self.tmp, 'no_such_folder'))
        self.assertEqual((rc, out), (2, ''), err)
        self.assertIn('no_such_folder', err)


if __name__ == '__main__':
    unittest.main()
