#!/usr/bin/env bash
# sealed.sh CMD [ARGS...]: runs CMD in a network namespace of its own that has only loopback, so
# that nothing of a run (master, XML-RPC servers, and the TCPROS servers roscpp binds to every
# interface) can be reached from another machine, and every run has the whole port space to
# itself (no port clash between runs going in parallel).
#   - as root: `unshare --net`; as a normal user: `unshare -rn` where user namespaces are allowed;
#   - where neither is allowed, CMD runs unsealed (the harness then retries a run that lost its
#     master's port to another process) and one line on stderr says so;
#   - EE_SEALED=0 opts out (e.g. to reach a run from RViz on another machine).
# Inside, EE_SEALED_NS=1 is set, so that a nested call does not unshare again. Output of
# `sealed.sh --mode`: sealed-root, sealed-user or unsealed (what a run here would get).
set -euo pipefail
export PATH="$PATH:/usr/sbin:/sbin"  # ip (iproute2) for a normal user too
mode() {
  if [ "${EE_SEALED:-1}" = 0 ]; then echo unsealed; return; fi
  if unshare --net true 2>/dev/null; then echo sealed-root; return; fi
  if unshare -rn true 2>/dev/null; then echo sealed-user; return; fi
  echo unsealed
}
if [ "${1:-}" = "--mode" ]; then mode; exit 0; fi
if [ $# -eq 0 ]; then echo "usage: sealed.sh CMD [ARGS...] | --mode" >&2; exit 2; fi
if [ "${EE_SEALED_NS:-0}" = 1 ]; then exec "$@"; fi
# Inside the new namespace: bring loopback up (it starts down), then become CMD.
inner='if command -v ip > /dev/null; then ip link set lo up;
       else echo "sealed.sh: no ip command (iproute2) to bring loopback up" >&2; exit 1; fi
       export EE_SEALED_NS=1; exec "$@"'
case "$(mode)" in
  sealed-root) exec unshare --net sh -c "$inner" sealed "$@" ;;
  sealed-user) exec unshare -rn sh -c "$inner" sealed "$@" ;;
  *)
    if [ "${EE_SEALED:-1}" != 0 ]; then
      echo "sealed.sh: network namespaces are not allowed here; running unsealed" >&2
    fi
    exec "$@" ;;
esac
