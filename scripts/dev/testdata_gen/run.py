"""One generation run: the output folder, the progress log and the README
sections collected so far (in README order)."""

import os


class Run:
    """Where files go and what has been documented.

    root: output folder (created as needed); log: a text stream for the one
    progress line per written file, or None for silence."""

    def __init__(self, root, log=None):
        self.root = root
        self.log = log
        self.sections = []  # (title, markdown lines)

    def path(self, relpath):
        return os.path.join(self.root, relpath)

    def write(self, relpath, data, what):
        """Write bytes to root/relpath (folders created) and log one line."""
        path = self.path(relpath)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'wb') as fh:
            fh.write(data)
        if self.log is not None:
            print('%-34s %7d bytes  %s' % (relpath, len(data), what), file=self.log)

    def section(self, title, lines):
        """Add one README section (markdown lines, without the heading)."""
        self.sections.append((title, lines))
