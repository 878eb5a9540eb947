#!/usr/bin/env bash
# `cmake --install` gives a formsim that works without its source tree (the
# installed copies read models/ and the plot scripts from the installed share/formsim):
#
#   install_test.sh BUILD_DIR SOURCE_DIR PYTHON_INSTALL_DIR|-
#
# installs BUILD_DIR into a new temporary folder's prefix/ (outside the build tree, whose own
# program and module read the source tree), then moves the prefix to moved/ (so nothing may
# point at the prefix it was installed to), and checks, with FORMSIM_DATA_DIR unset and from
# another working directory:
# - `formsim --version` (found on PATH) names moved/share/formsim as its data;
# - the installed data is the source tree's (models/, scenarios/, studies/, the plot scripts);
# - the installed program flies the report's scenario on the kinematic plant and a second of it
#   on the MuJoCo plant (the airframe's MJCF from the installed models), and plots the first
#   with the installed scripts;
# - the installed Python package (PYTHON_INSTALL_DIR relative to the prefix; - when it is not
#   built) is the one imported, names the same data (also when imported through a relative
#   PYTHONPATH from another folder than the one it then works in), and flies a run.
# The temporary folder is removed at the end, unless the test failed.
set -euo pipefail

if [ "$#" -ne 3 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR PYTHON_INSTALL_DIR|-" >&2
  exit 2
fi
build="$(cd "$1" && pwd -P)"
source_dir="$(cd "$2" && pwd -P)"
python_dir="$3"
work="$(cd "$(mktemp -d "${TMPDIR:-/tmp}/formsim-install-test-XXXXXX")" && pwd -P)"

fail() {
  echo "install_test: FAIL: $* (files kept in $work)" >&2
  exit 1
}
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 ||
  { cat "$work/install.log" >&2; fail "cmake --install failed"; }
mv "$work/prefix" "$work/moved"
prefix="$work/moved"
data="$prefix/share/formsim"
unset FORMSIM_DATA_DIR
export PATH="$prefix/bin:$PATH"
cd /

[ "$(command -v formsim)" = "$prefix/bin/formsim" ] || fail "formsim on PATH is $(command -v formsim)"
version="$(formsim --version)"
echo "$version"
data_line="$(sed -n 2p <<<"$version")"
[ "$data_line" = "data: $data" ] ||
  fail "the installed formsim reads its data from '${data_line#data: }', not '$data'"

for d in models scenarios studies scripts/formsim_plots; do
  diff -r -x __pycache__ "$source_dir/$d" "$data/$d" >/dev/null || fail "$data/$d differs from the source's"
done
for f in plot_run.py plot_compare.py plot_study.py; do
  cmp -s "$source_dir/scripts/$f" "$data/scripts/$f" || fail "$data/scripts/$f differs from the source's"
done

formsim run --no-plots --out "$work/run" >"$work/run.log" 2>&1 ||
  { cat "$work/run.log" >&2; fail "the installed formsim's report run failed"; }
[ -s "$work/run/summary.json" ] || fail "the report run wrote no summary.json"
formsim run --plant dynamic --set duration_s=1 --no-plots --out "$work/dynamic" >"$work/dynamic.log" 2>&1 ||
  { cat "$work/dynamic.log" >&2; fail "the installed formsim's MuJoCo run failed"; }
formsim plot "$work/run" >"$work/plot.log" 2>&1 ||
  { cat "$work/plot.log" >&2; fail "formsim plot with the installed scripts failed"; }
pngs="$(find "$work/run" -name '*.png' | wc -l)"
[ "$pngs" -ge 1 ] || fail "formsim plot wrote no PNG"
echo "install_test: the installed program ran both plants and drew $pngs figures"

if [ "$python_dir" != "-" ]; then
  PYTHONPATH="$prefix/$python_dir" /usr/bin/python3 -B - "$prefix/$python_dir" "$data" "$work/py" <<'EOF'
import os, sys
import formsim
package, data, out = sys.argv[1:4]
where = os.path.dirname(os.path.realpath(formsim.__file__))
assert where == os.path.join(package, "formsim"), f"imported {where}, not the installed package"
assert formsim.data_dir() == data, f"the package reads its data from {formsim.data_dir()}, not {data}"
result = formsim.run(formsim.load_scenario(overrides={"duration_s": 20}), out=out)
assert result.summary["plant"] == "kinematic", result.summary.get("plant")
print(f"install_test: the installed package ({where}) flew {result.summary['duration_s']} s")
EOF
  # Imported through a relative PYTHONPATH, then the working folder changes: the same data.
  (cd "$work" && PYTHONPATH="moved/$python_dir" /usr/bin/python3 -B -c "
import os, sys, formsim
os.chdir('/')
sys.exit(0 if formsim.data_dir() == '$data' else 'relative PYTHONPATH: the package reads ' + formsim.data_dir())
") || fail "the package imported through a relative PYTHONPATH does not read $data"
fi
rm -rf "$work"
echo "install_test: ok"
