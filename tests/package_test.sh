#!/usr/bin/env bash
# package_test.sh DEB: the .deb scripts/package.sh builds, unpacked into a scratch root as dpkg
# would install it: its Depends resolve on this Debian, and the CLI, the default simulation, the
# man pages, the manual and `import hydroservo` work from there, with no build tree on any path.
set -euo pipefail
deb=$(realpath "$1")
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
fail() { echo "package_test: $*" >&2; exit 1; }

depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
abi=$(/usr/bin/python3 -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
for lib in libfmt9 libtomlplusplus3 libsundials-cvode6 libsimavr2 python3-numpy "python3 (>= $abi)" "python3 (<< "; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib (the binary links it): $depends"
done
# apt resolves every dependency from Debian's archive (a dry run: nothing is installed).
if command -v apt-get >/dev/null; then
  apt-get install -s -qq "$deb" >"$root/apt.log" 2>&1 || { cat "$root/apt.log"; fail "apt cannot install $deb"; }
fi

dpkg-deb -x "$deb" "$root"
bin="$root/usr/bin/hydroservo"
[ -x "$bin" ] || fail "no usr/bin/hydroservo in $deb"
version=$(dpkg-deb -f "$deb" Version)
[ "$("$bin" --version)" = "hydroservo $version" ] || fail "--version says $("$bin" --version), the package $version"

(cd "$root" && "$bin" simulate --out run >summary.txt) || fail "the default simulation failed"
grep -q "rise time (10-90 %) *0.3056 s" "$root/summary.txt" || fail "default run: $(cat "$root/summary.txt")"
[ -f "$root/run/signals.csv" ] && [ -f "$root/run/metrics.json" ] || fail "the default run wrote no signals/metrics"

for page in hydroservo hydroservo-simulate hydroservo-sweep hydroservo-keys; do
  [ -f "$root/usr/share/man/man1/$page.1" ] || fail "no man page $page.1"
done
man -l "$root/usr/share/man/man1/hydroservo-simulate.1" 2>/dev/null | grep -q -- "--out" \
  || fail "hydroservo-simulate.1 does not document --out"
[ -f "$root/usr/share/doc/hydroservo/manual/index.html" ] || fail "no manual (scripts/docs.sh)"
[ -f "$root/usr/share/doc/hydroservo/manual/mathjax/MathJax.js" ] || fail "the manual without its MathJax"
[ -f "$root/usr/share/hydroservo/examples/press_with_pump.toml" ] || fail "no examples"
[ -f "$root/usr/share/hydroservo/firmware/hs_pid.c" ] || fail "no firmware sources"
[ -f "$root/usr/share/hydroservo/firmware/hs_pid_atmega328p.elf" ] || fail "no ATmega328P build"
"$bin" simulate "$root/usr/share/hydroservo/examples/press_with_pump.toml" --out "$root/pump" >/dev/null \
  || fail "the installed pump example does not run"
# Processor in the loop on the installed ATmega328P build (found beside usr/bin, not the build's).
printf '[controller]\nkind = "pd_microcontroller"\nfirmware = true\ntarget = "atmega328p"\n' >"$root/pil.toml"
(cd "$root" && "$bin" simulate pil.toml --out pil >pil.txt) || fail "PIL from the package: $(cat "$root/pil.txt")"
grep -q "rise time (10-90 %) *0.3056 s" "$root/pil.txt" || fail "PIL from the package: $(cat "$root/pil.txt")"

# Debian's interpreter, the package's dist-packages only: not the build tree's module.
py=$(env -i PATH=/usr/bin:/bin PYTHONPATH="$root/usr/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 \
  /usr/bin/python3 -c '
import hydroservo as hs
r = hs.simulate(hs.Scenario())
print(hs.__version__, hs.__file__, round(r.metrics["rise_time_s"], 4))')
read -r py_version py_file py_rise <<<"$py"
[ "$py_version" = "$version" ] || fail "Python's __version__ $py_version, the package $version"
case $py_file in "$root"/usr/lib/python3/dist-packages/hydroservo/*) ;; *) fail "imported $py_file";; esac
[ "$py_rise" = "0.3056" ] || fail "Python's default rise time $py_rise s"
echo "package_test: $deb installs and runs (hydroservo $version)"
