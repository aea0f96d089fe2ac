#!/usr/bin/env bash
# Starts or stops the PostgreSQL server the storage tests use: a fresh cluster
# in a temporary folder, listening on a free loopback port only, trusted local
# connections, fsync off (the tests kill workers, not the server).
#
#   postgres_server.sh start STATE_DIR   # writes STATE_DIR/url: postgresql://rl@127.0.0.1:PORT
#   postgres_server.sh stop STATE_DIR
#
# PostgreSQL refuses to run as root; as root the server runs as 'nobody'.
set -euo pipefail
action=${1:?start or stop}
state=${2:?state folder}
mkdir -p "$state"

bindir=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
if [[ -z "$bindir" || ! -x "$bindir/initdb" ]]; then
  echo "postgres_server.sh: no PostgreSQL server binaries (Debian package 'postgresql')" >&2
  exit 1
fi
as_server=()
if [[ $(id -u) -eq 0 ]]; then as_server=(runuser -u nobody --); fi

stop() {
  [[ -f "$state/data_dir" ]] || return 0
  local data
  data=$(cat "$state/data_dir")
  "${as_server[@]}" "$bindir/pg_ctl" -D "$data/cluster" -m immediate -w stop >/dev/null 2>&1 || true
  rm -rf "$data"
  rm -f "$state/data_dir" "$state/url"
}

case "$action" in
  start)
    stop  # a server a killed ctest left behind
    data=$(mktemp -d "${TMPDIR:-/tmp}/rl-postgres.XXXXXX")
    echo "$data" > "$state/data_dir"
    chmod 755 "$data"
    if [[ $(id -u) -eq 0 ]]; then chown nobody "$data"; fi
    "${as_server[@]}" "$bindir/initdb" -D "$data/cluster" -U rl --auth=trust --no-sync \
      -E UTF8 --locale=C >"$data/initdb.log" 2>&1 ||
      { cat "$data/initdb.log" >&2; exit 1; }
    for attempt in 1 2 3 4 5 6 7 8; do
      port=$((20000 + RANDOM % 40000))
      if "${as_server[@]}" "$bindir/pg_ctl" -D "$data/cluster" -l "$data/server.log" -w -t 30 \
           -o "-c listen_addresses=127.0.0.1 -p $port -c unix_socket_directories=$data -c fsync=off -c max_connections=50" \
           start >/dev/null 2>&1; then
        echo "postgresql://rl@127.0.0.1:$port" > "$state/url"
        echo "postgres_server.sh: PostgreSQL on 127.0.0.1:$port, cluster in $data"
        exit 0
      fi
    done
    echo "postgres_server.sh: the server did not start; its log:" >&2
    cat "$data/server.log" >&2 || true
    exit 1
    ;;
  stop)
    stop
    ;;
  *)
    echo "postgres_server.sh: start or stop, not '$action'" >&2
    exit 2
    ;;
esac
