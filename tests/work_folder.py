"""The Python tests' twin of work_folder.sh: `with work_folder(NAME) as work:` gives a fresh folder of the test's own
(mktemp under $TMPDIR, else /tmp), removed with its files when the block ends normally, kept and its path printed
when it raises (a failed assertion)."""
import contextlib
import shutil
import tempfile


@contextlib.contextmanager
def work_folder(name):
    work = tempfile.mkdtemp(prefix=f"dpm-{name}-")
    try:
        yield work
    except BaseException:
        print(f"kept the files of the failed test in {work}")
        raise
    shutil.rmtree(work)
