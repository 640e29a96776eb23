#!/bin/sh
# install.sh install|uninstall DESTDIR PREFIX - `make install` / `make uninstall`
# (docs/install.md).  install copies the build into DESTDIR/PREFIX and lists every file
# and link it made, relative to PREFIX, in share/bpsim/install-manifest.txt; uninstall
# removes exactly those, then the directories that belong to bpsim alone when they are
# empty.  Environment (from the Makefile): BUILD, VERSION, SONAME, LDLIBS.
set -eu
action=$1
root=$2$3
prefix=$3
here=$(cd "$(dirname "$0")/.." && pwd)
manifest=share/bpsim/install-manifest.txt
# directories of bpsim's own, deepest first (removed by uninstall when empty)
own_dirs="libexec/bpsim share/bpsim/cases share/bpsim share/doc/bpsim include/bpsim"

case $prefix in /*) ;; *) echo "install.sh: PREFIX must be an absolute path" >&2; exit 2;; esac

# the Python package's directory under PREFIX, as Debian's python3 (python3-numpy's
# interpreter; PYTHON overrides it) searches it
python_dir() {
    if [ "$prefix" = /usr ]; then echo lib/python3/dist-packages
    else "${PYTHON:-/usr/bin/python3}" -c 'import sys; print("lib/python%d.%d/dist-packages" % sys.version_info[:2])'
    fi
}

put() {   # put MODE SRC REL: copy SRC to PREFIX/REL
    install -D -m "$1" "$2" "$root/$3"
    echo "$3" >>"$root/$manifest.tmp"
}

link() {  # link TARGET REL: symbolic link PREFIX/REL -> TARGET
    ln -sfn "$1" "$root/$2"
    echo "$2" >>"$root/$manifest.tmp"
}

pc_file() {
    cat <<EOF
prefix=$prefix
exec_prefix=\${prefix}
libdir=\${exec_prefix}/lib
includedir=\${prefix}/include

Name: bpsim
Description: beam-pendulum-cable transient simulator (the public interface bpsim/bpsim.h)
Version: $VERSION
Libs: -L\${libdir} -lbpsim
Libs.private: $LDLIBS
Cflags: -I\${includedir}
EOF
}

do_install() {
    B=${BUILD:-build}
    case $B in /*) ;; *) B=$here/$B;; esac
    for f in "$B/bpsim" "$B/bpsim.1" "$B/libbpsim.a" "$B/libbpsim.so.$VERSION"; do
        [ -f "$f" ] || { echo "install.sh: $f is missing (run make first)" >&2; exit 2; }
    done
    mkdir -p "$root/share/bpsim"
    : >"$root/$manifest.tmp"
    put 755 "$B/bpsim" bin/bpsim
    for s in "$here"/scripts/plot-*.sh; do put 755 "$s" "libexec/bpsim/${s##*/}"; done
    for c in "$here"/cases/*.ini; do put 644 "$c" "share/bpsim/cases/${c##*/}"; done
    put 644 "$here/README.md" share/doc/bpsim/README.md
    for d in "$here"/docs/*.md; do put 644 "$d" "share/doc/bpsim/${d##*/}"; done
    put 644 "$B/bpsim.1" share/man/man1/bpsim.1
    put 755 "$B/libbpsim.so.$VERSION" "lib/libbpsim.so.$VERSION"
    link "libbpsim.so.$VERSION" "lib/$SONAME"
    link "$SONAME" lib/libbpsim.so
    put 644 "$B/libbpsim.a" lib/libbpsim.a
    put 644 "$here/include/bpsim/bpsim.h" include/bpsim/bpsim.h
    pc_file >"$B/bpsim.pc"
    put 644 "$B/bpsim.pc" lib/pkgconfig/bpsim.pc
    if [ -d "$here/python/bpsim" ]; then
        py=$(python_dir)
        for f in "$here"/python/bpsim/*.py; do put 644 "$f" "$py/bpsim/${f##*/}"; done
    fi
    echo "$manifest" >>"$root/$manifest.tmp"
    mv "$root/$manifest.tmp" "$root/$manifest"
    echo "bpsim $VERSION installed in $root ($(wc -l <"$root/$manifest") files; make uninstall removes them)"
}

do_uninstall() {
    [ -f "$root/$manifest" ] || { echo "install.sh: no bpsim install in $root ($manifest missing)" >&2; exit 2; }
    n=0
    dirs=""
    while IFS= read -r f; do
        case $f in ''|/*|*..*) echo "install.sh: bad manifest entry '$f'" >&2; exit 2;; esac
        [ "$f" = "$manifest" ] && continue
        if [ -e "$root/$f" ] || [ -L "$root/$f" ]; then rm -f "$root/$f"; n=$((n + 1)); fi
        case $f in */bpsim/*.py)   # and the byte code python3 compiled from it
            b=${f##*/}
            rm -f "$root/${f%/*}/__pycache__/${b%.py}".*.pyc
            dirs="$dirs ${f%/*}/__pycache__ ${f%/*}";;
        esac
    done <"$root/$manifest"
    rm -f "$root/$manifest"
    for d in $dirs $own_dirs; do
        if [ -d "$root/$d" ]; then rmdir "$root/$d" 2>/dev/null ||
            echo "install.sh: kept $root/$d (it holds files bpsim did not install)" >&2; fi
    done
    echo "bpsim uninstalled from $root ($n files and links removed)"
}

case $action in
install) do_install ;;
uninstall) do_uninstall ;;
*) echo "usage: install.sh install|uninstall DESTDIR PREFIX" >&2; exit 2 ;;
esac
