#!/usr/bin/env bash
# The Dockerfile without a Docker engine: its structure is checked from its
# text, its build stage is run on this machine (scripts/docker-build into a
# scratch DESTDIR, with a fresh build directory), the runtime stage's package
# list is checked against Debian's archive and against the libraries the
# programs really load, and the installed server is started the way the
# image starts it (the Dockerfile's CMD and ENV, as nobody) and probed with
# the Dockerfile's own HEALTHCHECK command and a POST /design.
# Usage: tests/docker/run.sh BUILD (unused: the stage builds afresh).
# Ends with "N passed, N failed".
set -u
# shellcheck source=tests/lib.sh
. "$(dirname "$0")/../lib.sh"

fails() { ! "$@"; }
# contains NEEDLE TEXT, has_word WORD LIST
contains() { case $2 in *"$1"*) ;; *) return 1 ;; esac; }
has_word() { contains " $1 " " $2 "; }
# A user (name or uid, maybe with :group) that is set and is not root.
non_root() { [ -n "$1" ] && [ "${1%%:*}" != root ] && [ "${1%%:*}" != 0 ]; }
# apt_field PACKAGE LINE: Debian's record of PACKAGE (in $TMP/apt, filled
# by one apt-cache call, which is slow) has LINE.
apt_field() {
    awk -v p="Package: $1" -v want="$2" 'BEGIN { RS = ""; FS = "\n" }
        { mine = 0; for (i = 1; i <= NF; i++) if ($i == p) mine = 1
          if (mine) for (i = 1; i <= NF; i++) if ($i == want) found = 1 }
        END { exit !found }' "$TMP/apt"
}
# The package owning a file, from dpkg's file lists (dpkg -S is slow); with
# usrmerge dpkg may know it under /lib or /bin rather than where it is found.
package_of() {
    grep -lxF -e "$1" -e "$(readlink -f "$1")" -e "${1#/usr}" -e "/usr${1#/usr}" \
        /var/lib/dpkg/info/*.list 2>/dev/null | head -n 1 |
        sed 's|.*/||; s|:.*||; s|\.list$||'
}

# ------------------------------------------------- the Dockerfile's text
# Instructions one a line: comments dropped, continuation lines joined.
sed -e '/^[[:space:]]*#/d' Dockerfile |
    sed -e ':a' -e '/\\$/{N;s/\\\n//;ba' -e '}' |
    sed -e '/^[[:space:]]*$/d' >"$TMP/instructions"
# The runtime stage: everything after the last FROM.
awk '/^FROM /{n++} {print n "\t" $0}' "$TMP/instructions" >"$TMP/staged"
last=$(grep -c '^FROM ' "$TMP/instructions")
runtime() { awk -F'\t' -v n="$last" '$1 == n {print $2}' "$TMP/staged"; }
build_stage() { awk -F'\t' '$1 == 1 {print $2}' "$TMP/staged"; }

froms=$(grep '^FROM ' "$TMP/instructions" | tr -s ' ')
check "two stages: debian:bookworm AS build, then debian:bookworm-slim" \
    test "$froms" = "FROM debian:bookworm AS build
FROM debian:bookworm-slim"
check "the build stage runs scripts/docker-build deps" \
    grep -qx 'RUN scripts/docker-build deps' <(build_stage)
check "the build stage runs scripts/docker-build install /out" \
    grep -qx 'RUN scripts/docker-build install /out' <(build_stage)
user=$(runtime | sed -n 's/^USER[[:space:]]*//p' | tail -n 1)
check "the runtime stage has a non-root USER ($user)" non_root "$user"
check "EXPOSE 8080" grep -qx 'EXPOSE 8080' <(runtime)
health=$(runtime | sed -n 's/^HEALTHCHECK .* CMD //p')
check "a HEALTHCHECK probing /healthz" contains /healthz "$health"
cmd_json=$(runtime | sed -n 's/^CMD //p')
check "CMD binds 0.0.0.0" \
    test "$(jq -c . <<<"$cmd_json" 2>/dev/null)" = '["ftmd-server","--bind","0.0.0.0"]'
port_env=$(runtime | sed -n 's/^ENV FTMD_PORT=//p')
check "ENV FTMD_PORT matches EXPOSE" test "$port_env" = 8080

# The runtime packages: the words after --no-install-recommends.
runtime_pkgs=$(runtime | sed -n 's/.*apt-get install [^&]*--no-install-recommends \([^&]*\).*/\1/p')
read -r -a pkgs <<<"$runtime_pkgs"
runtime_pkgs=${pkgs[*]}
check "the runtime stage installs packages ($runtime_pkgs)" test -n "$runtime_pkgs"
# Commands the runtime stage runs must be in bookworm-slim, whose packages
# are Debian's Priority: required set (debootstrap --variant=minbase).
commands="groupadd useradd bash"
declare -A owner
for c in $commands; do owner[$c]=$(package_of "$(command -v "$c")"); done
apt-cache show "${pkgs[@]}" "${owner[@]}" >"$TMP/apt" 2>/dev/null
for p in "${pkgs[@]}"; do
    check "Debian has runtime package $p" apt_field "$p" "Package: $p"
done
for c in $commands; do
    check "$c (package ${owner[$c]:-?}) is in the slim base" \
        apt_field "${owner[$c]:-?}" "Priority: required"
done

# The runtime stage's account commands, run on a scratch copy of this
# machine's account files (groupadd/useradd --root), must make USER's uid
# and gid.
accounts_run=$(runtime | sed -n 's/^RUN \(.*useradd .*\)$/\1/p')
check "the runtime stage creates its user" test -n "$accounts_run"
if [ "$(id -u)" -eq 0 ] && [ -n "$accounts_run" ]; then
    accounts=$TMP/accounts
    mkdir -p "$accounts/etc"
    cp /etc/passwd /etc/group /etc/shadow /etc/gshadow /etc/login.defs "$accounts/etc/"
    with_root=$(sed -E "s#(^|&& *)(groupadd|useradd) #\\1\\2 --root $accounts #g" <<<"$accounts_run")
    if sh -c "$with_root" 2>"$TMP/accounts.log"; then
        ok "the runtime stage's account commands run"
    else
        not_ok "the runtime stage's account commands run"; cat "$TMP/accounts.log"
    fi
    made=$(awk -F: -v u="${user%%:*}" '$3 == u {print $3 ":" $4}' "$accounts/etc/passwd")
    check "they make the user USER names (${made:-none})" test "$made" = "$user"
else
    echo "skip - the account commands need root"
fi

# ------------------------------------------------------ the build stage
out=$TMP/out
start=$SECONDS
if BUILD=$TMP/build scripts/docker-build deps >"$TMP/deps.log" 2>&1; then
    ok "scripts/docker-build deps"
else
    not_ok "scripts/docker-build deps"; cat "$TMP/deps.log"
fi
if BUILD=$TMP/build scripts/docker-build install "$out" >"$TMP/build.log" 2>&1; then
    ok "scripts/docker-build install (fresh build, $((SECONDS - start)) s)"
else
    not_ok "scripts/docker-build install"; tail -n 30 "$TMP/build.log"
fi
# Every COPY --from=build source must exist in what the stage installed.
while read -r src; do
    check "the build stage produced $src" test -e "$out${src#/out}"
done < <(runtime | sed -n 's/^COPY --from=build \([^ ]*\) .*/\1/p')
for b in ftmd ftmd-server; do
    check "installed /usr/bin/$b is executable" test -x "$out/usr/bin/$b"
done

# Every shared library the programs link comes from a runtime package, or
# from libc6, which every Debian image has.
for b in "$out/usr/bin/ftmd" "$out/usr/bin/ftmd-server"; do
    for lib in $(readelf -d "$b" 2>/dev/null | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
        path=$(ldd "$b" | awk -v l="$lib" '$1 == l {print $3}')
        pkg=$(package_of "$path")
        check "$(basename "$b") needs $lib from ${pkg:-?}, which the image has" \
            has_word "${pkg:-?}" "libc6 $runtime_pkgs"
    done
done

# ------------------------------------------------- the image's command
# As the image runs it: its CMD with its ENV, from the installed tree, as an
# unprivileged user; FTMD_PORT=0 picks a free port.
chmod 755 "$TMP"
# A prefix, not a function, so that the background job's pid is the
# server's own (setpriv and env exec it).
as_user=()
[ "$(id -u)" -eq 0 ] && as_user=(setpriv --reuid=nobody --regid=nogroup --clear-groups --)
mapfile -t cmd < <(jq -r '.[]' <<<"$cmd_json")
"${as_user[@]}" env PATH="$out/usr/bin:$PATH" FTMD_PORT=0 "${cmd[@]}" \
    >"$TMP/server.out" 2>"$TMP/server.log" &
PID=$!
wait_port '0\.0\.0\.0' "$TMP/server.out"
check "the server listens on 0.0.0.0 (port ${PORT:-none})" test -n "$PORT"
uid=$(awk '/^Uid:/ {print $2}' "/proc/$PID/status" 2>/dev/null)
check "the server runs as a non-root user (uid ${uid:-?})" non_root "$uid"

# The HEALTHCHECK's CMD, run as Docker runs a shell-form command.
healthcheck() { "${as_user[@]}" env FTMD_PORT="$PORT" timeout 5 /bin/sh -c "$health"; }
check "the HEALTHCHECK command passes against the running server" healthcheck

"$out/usr/bin/ftmd" design examples/design.json >"$TMP/want.json"
code=$(curl -s --max-time 30 -o "$TMP/got.json" -w '%{http_code}' \
    -d @examples/design.json "$URL/design")
check "POST /design answers 200" test "$code" = 200
check "POST /design answers, byte for byte, what the installed ftmd prints" \
    cmp -s "$TMP/got.json" "$TMP/want.json"
# The image ships no web directory: the page must be inside the binary.
type=$(curl -s --max-time 30 -o /dev/null -w '%{http_code} %{content_type}' \
    "$URL/")
check "GET / serves the page from the binary ($type)" contains "200 text/html" "$type"

stop_server
check "SIGTERM (docker stop) exits 0 (rc $RC)" test "$RC" = 0
check "the HEALTHCHECK command fails once the server is gone" \
    fails healthcheck 2>/dev/null

summary
