"""Command line: `make_testdata.py [OUTDIR]` writes the files;
`make_testdata.py --check [--against DIR]` compares a fresh generation with DIR."""

import argparse
import os
import sys

from .check import run_check
from .generate import generate


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
TESTDATA = os.path.join(ROOT, 'testdata')


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog='make_testdata.py',
        description='Generate the volskin glTF test characters (default into testdata/), or check that a folder '
                    'holds exactly what the generator writes.')
    ap.add_argument('outdir', nargs='?', help='output folder (default: %s)' % TESTDATA)
    ap.add_argument('--check', action='store_true',
                    help='regenerate into a temporary folder and compare with testdata/ (or --against DIR); '
                         'writes nothing there; exit 0 identical, 1 different, 2 error')
    ap.add_argument('--against', metavar='DIR', help='with --check: the folder to compare (default: testdata/)')
    args = ap.parse_args(argv)
    if args.check and args.outdir:
        ap.error('--check takes no OUTDIR (use --against DIR)')
    if args.against and not args.check:
        ap.error('--against needs --check')
    return args


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    if args.check:
        return run_check(args.against or TESTDATA, sys.stdout, sys.stderr)
    generate(args.outdir or TESTDATA, log=sys.stdout)
    return 0
