# Sourced by the bench scripts: sets `def` to the folder of Cura's printer
# definitions (fdmprinter.def.json) that CuraEngine needs, or leaves it
# empty: from CURA_DEFINITIONS, an installed cura package, or the cura
# package unpacked into ~/.cache/tessera/cura (its desktop dependencies,
# Qt and Python, are not needed by CuraEngine).
def="${CURA_DEFINITIONS:-}"
cache="${XDG_CACHE_HOME:-$HOME/.cache}/tessera/cura"
for d in /usr/share/cura/resources/definitions "$cache/usr/share/cura/resources/definitions"; do
  [ -z "$def" ] && [ -f "$d/fdmprinter.def.json" ] && def="$d"
done
if [ -z "$def" ] && command -v CuraEngine >/dev/null && command -v apt-get >/dev/null; then
  mkdir -p "$cache"
  if (cd "$cache" && apt-get download cura >/dev/null 2>&1 && dpkg-deb -x cura_*.deb . && rm -f cura_*.deb); then
    def="$cache/usr/share/cura/resources/definitions"
  fi
fi
