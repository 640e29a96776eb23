#!/bin/sh
# test_python.sh - run tests/test_python.py (the Python module against the command line)
# with Debian's python3 on the build tree's libbpsim.so and python/ (docs/python.md).
# Under make sanitize (BPSIM_XCFLAGS has -fsanitize=address) the library needs the
# sanitizer runtimes loaded first: they are preloaded, leak checking off (the
# interpreter's own allocations are not ours).
set -u
BPSIM=${BPSIM:-build/bpsim}
here=$(cd "$(dirname "$0")/.." && pwd)
B=$(cd "$(dirname "$BPSIM")" && pwd)
cd "$here" || exit 2
case ${BPSIM_XCFLAGS:-} in
*-fsanitize=address*)
    LD_PRELOAD="$(${CC:-cc} -print-file-name=libasan.so) $(${CC:-cc} -print-file-name=libubsan.so)"
    ASAN_OPTIONS=detect_leaks=0
    export LD_PRELOAD ASAN_OPTIONS ;;
esac
# bpsim computes with one BLAS thread (docs/reliability.md §10): the library in the
# interpreter must too, for its results to equal the command line's field for field
OPENBLAS_NUM_THREADS=1
export OPENBLAS_NUM_THREADS
BPSIM="$B/bpsim" BPSIM_LIB="$B/libbpsim.so.0" PYTHONPATH="$here/python" PYTHONDONTWRITEBYTECODE=1 \
    /usr/bin/python3 tests/test_python.py
