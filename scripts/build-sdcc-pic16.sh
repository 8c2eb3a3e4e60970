#!/usr/bin/env bash
# Builds SDCC's pic16 port (C for the PIC18, the paper's PIC18F458) from Debian's own sdcc source
# package: Debian 12's sdcc binary is configured without the PIC ports, and no other Debian package
# compiles C for the PIC18. Prints the install prefix on stdout (PREFIX/bin/sdcc,
# PREFIX/share/sdcc/{include,lib/pic16}); everything else goes to stderr.
#
# Only what the firmware needs is built: the compiler and its preprocessor, and the free pic16
# libraries libc, libm, libsdcc and the crt0 start-up objects (--disable-non-free: no device
# headers or device libraries; firmware/pic18/p18f458_sfr.h declares the registers it uses).
#
# The result is cached under ${XDG_CACHE_HOME:-$HOME/.cache}/hydroservo/, outside the clone (CI
# runs on a fresh clone of a reused machine), keyed by the sdcc version of the machine's Debian
# archive and this script's hash: a second run costs nothing, a changed script or a new Debian
# sdcc builds again. About 3-4 minutes on 2 cores.
#
# The source comes through apt with a private copy of the machine's own Debian archive entries
# turned into deb-src lines (its own lists and cache too): the machine's apt configuration is read,
# never changed. Needs gputils, bison, flex, texinfo, libboost-dev, dpkg-dev, xz-utils
# (scripts/setup.sh installs them).
#   scripts/build-sdcc-pic16.sh            build if needed, print the prefix
set -euo pipefail

script=$(readlink -f "${BASH_SOURCE[0]}")
cache_root="${XDG_CACHE_HOME:-$HOME/.cache}/hydroservo"
log() { echo "build-sdcc-pic16: $*" >&2; }
die() {
  log "error: $*"
  exit 1
}

for tool in gpasm gplink gplib bison flex makeinfo dpkg-source xz g++ make; do
  command -v "$tool" >/dev/null || die "$tool is missing (scripts/setup.sh installs it)"
done
mkdir -p "$cache_root"

# The machine's Debian archive entries, as deb-src: only entries whose suite is this release's
# (bookworm, bookworm-updates, bookworm-security), so that third-party repositories stay out.
codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
[ -n "$codename" ] || die "/etc/os-release names no VERSION_CODENAME"
apt_dir="$cache_root/apt"
apt_options=(-o Dir::Etc::SourceList=/dev/null -o "Dir::Etc::SourceParts=$apt_dir/sources.list.d"
  -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::Cache=$apt_dir/cache"
  -o Dir::Etc::Preferences=/dev/null -o Dir::Etc::PreferencesParts=/dev/null)
write_source_entries() {
  mkdir -p "$apt_dir/sources.list.d" "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial"
  local out="$apt_dir/sources.list.d/debian-src.list"
  : >"$out.tmp"
  # One-line format (/etc/apt/sources.list and *.list): "deb [options] URI SUITE COMPONENTS".
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk -v c="$codename" '$1 == "deb" {
        i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
        s = $(i + 1); if (s == c || s == c "-updates" || s == c "-security") {
          sub(/^deb/, "deb-src"); print } }' "$f" >>"$out.tmp"
  done
  # deb822 format (*.sources): one stanza per blank-line-separated block.
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk -v c="$codename" 'function flush() {
        if (types ~ /(^| )deb( |$)/ && enabled != "no")
          for (j = 1; j <= n; j++) if (suite[j] == c || suite[j] == c "-updates" ||
                                       suite[j] == c "-security")
            for (u = 1; u <= nu; u++) {
              line = "deb-src"; if (signed != "") line = line " [signed-by=" signed "]"
              print line " " uri[u] " " suite[j] " " comps }
        types = ""; enabled = ""; signed = ""; comps = ""; n = 0; nu = 0 }
      /^[ \t]*$/ { flush(); next }
      /^#/ { next }
      { key = tolower($1); sub(/:$/, "", key); $1 = ""; sub(/^ /, "")
        if (key == "types") types = $0
        else if (key == "enabled") enabled = tolower($0)
        else if (key == "uris") nu = split($0, uri, " ")
        else if (key == "suites") n = split($0, suite, " ")
        else if (key == "components") comps = $0
        else if (key == "signed-by") signed = $0 }
      END { flush() }' "$f" >>"$out.tmp"
  done
  [ -s "$out.tmp" ] || die "no Debian archive entry for $codename in /etc/apt/sources.list{,.d}"
  mv "$out.tmp" "$out"
}

# The key: the sdcc version the machine's archive offers (no network needed), else the one the
# private deb-src lists name.
version=$(apt-cache policy sdcc 2>/dev/null | sed -n 's/^ *Candidate: //p')
if [ -z "$version" ] || [ "$version" = "(none)" ]; then
  write_source_entries
  log "updating the private deb-src lists ($apt_dir)"
  apt-get "${apt_options[@]}" -o APT::Sandbox::User=root -qq update >&2
  version=$(apt-cache "${apt_options[@]}" showsrc sdcc | sed -n 's/^Version: //p' | head -1)
  [ -n "$version" ] || die "the Debian archive offers no sdcc source package"
fi
script_hash=$(sha256sum "$script" | cut -c1-12)
name="sdcc-pic16-${version//[^A-Za-z0-9.+-]/_}-$script_hash"
prefix="$cache_root/$name"

if [ -f "$prefix/.complete" ]; then
  echo "$prefix"
  exit 0
fi

# One build at a time on a machine; the one that waited finds the result.
exec 9>"$cache_root/sdcc-pic16.lock"
flock 9
if [ -f "$prefix/.complete" ]; then
  echo "$prefix"
  exit 0
fi

started=$(date +%s)
work=$(mktemp -d "$cache_root/build.XXXXXX")
trap 'rm -rf "$work"' EXIT
write_source_entries
log "fetching Debian's sdcc $version source"
apt-get "${apt_options[@]}" -o APT::Sandbox::User=root -qq update >&2
(cd "$work" && apt-get "${apt_options[@]}" -o APT::Sandbox::User=root -qq source --download-only \
  "sdcc=$version" >&2) || die "apt-get source sdcc=$version failed"
dpkg-source --no-check -x "$work"/sdcc_*.dsc "$work/src" >&2

cd "$work/src"
ports=(mcs51 z80 z180 r2k r2ka r3ka sm83 tlcs90 ez80_z80 z80n ds390 ds400 pic14 hc08 s08 stm8
  pdk13 pdk14 pdk15 mos6502)
disabled=()
for p in "${ports[@]}"; do disabled+=("--disable-$p-port"); done
log "configuring (pic16 port only)"
./configure --prefix="$work/unused" "${disabled[@]}" --disable-ucsim --disable-sdcdb \
  --disable-sdbinutils --disable-non-free --disable-packihx --disable-dependency-tracking \
  >"$work/configure.log" 2>&1 || {
  tail -20 "$work/configure.log" >&2
  die "configure failed"
}

jobs=$(nproc)
# The compiler and its preprocessor (the part of `make sdcc-cc` that matters here: the top
# Makefile would also descend into the disabled support/sdbinutils).
log "building sdcpp and sdcc"
make -j"$jobs" -C support/cpp >"$work/make.log" 2>&1 && make -j"$jobs" -C src >>"$work/make.log" 2>&1 || {
  tail -20 "$work/make.log" >&2
  die "building the compiler failed"
}
# The pic16 library Makefile re-runs aclocal when the non-free .ac files it includes are
# missing (the dfsg source drops them): empty ones, dated in the past, stop that. libio needs the
# non-free device headers and is not built.
mkdir -p device/non-free/lib/pic16
touch -d 2000-01-01 device/non-free/lib/pic16/supported-devices.ac \
  device/non-free/lib/pic16/processors.ac
log "building the pic16 libraries (libc, libm, libsdcc, startup)"
for lib in libc libm libsdcc startup; do
  make -j"$jobs" -C device/lib/pic16/$lib >>"$work/make.log" 2>&1 || {
    tail -20 "$work/make.log" >&2
    die "building the pic16 $lib failed"
  }
done

# `make install` expects the parts that were disabled: install by hand.
stage="$work/prefix"
mkdir -p "$stage/bin" "$stage/share/sdcc/lib/pic16"
cp bin/sdcc bin/sdcpp "$stage/bin/"
cp -r device/include "$stage/share/sdcc/include"
find "$stage/share/sdcc/include" -name 'Makefile*' -delete
for lib in libc libm libsdcc; do
  found=$(find device/lib/pic16/$lib -maxdepth 1 -name '*.a' | head -1)
  [ -n "$found" ] || die "no $lib archive was built"
  cp "$found" "$stage/share/sdcc/lib/pic16/$(basename "${found%.a}").lib"
done
cp device/lib/pic16/startup/crt0*.o "$stage/share/sdcc/lib/pic16/"
printf 'sdcc %s (Debian source), pic16 port only, built by %s (%s)\n' "$version" \
  "scripts/build-sdcc-pic16.sh" "$script_hash" >"$stage/BUILD-INFO"
"$stage/bin/sdcc" -v >>"$stage/BUILD-INFO" 2>&1
touch "$stage/.complete"
rm -rf "$prefix"
mv "$stage" "$prefix"

# Older builds (another version or script) are of no further use.
for old in "$cache_root"/sdcc-pic16-*; do
  [ "$old" = "$prefix" ] || rm -rf "$old"
done
log "done in $(($(date +%s) - started)) s: $prefix"
echo "$prefix"
