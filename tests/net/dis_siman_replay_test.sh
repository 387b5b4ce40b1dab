#!/usr/bin/env bash
# Simulation management and replay over real UDP:
#  - a peer's Stop/Freeze freezes `keel run` (simulated time stops, the heartbeat goes on with
#    the frozen appearance bit) and its Start/Resume resumes it; both are acknowledged (tshark
#    decodes the Acknowledge PDUs: flags, response, request ids);
#  - the run is logged; `keel replay` of the log, with no sockets, decodes the same datagrams
#    in the kernel and reproduces the state hash, the contact list and the refusal counts.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 15
here=$(cd "$(dirname "$0")" && pwd)
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-dis-siman.XXXXXX)
at_exit 'rm -rf "$tmp"'
read -r p_peer p_keel < <($py "$here/free_ports.py" 2)
cat >"$tmp/keel.toml" <<CONF
[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[dds]
enabled = false
[dis]
exercise = 9
site = 3
application = 4
entity = 5
heartbeat_s = 1.0
simulation_manager = [60, 70]   # dis_peer.py's site and application
address = "127.0.0.1:$p_peer"
listen = "127.0.0.1:$p_keel"
[scripted_ownship]
enabled = true
depth_m = 30
[[scripted_ownship.leg]]
duration_s = 100
speed_mps = 4
CONF
# --duration 9 is simulated seconds: with 3 s frozen keel runs about 12 s; the peer outlasts it.
$py "$here/dis_peer.py" --listen "$p_peer" --to "$p_keel" --out "$tmp/rx" --seconds 13 --entities 2 \
  --freeze-at 2.5 --resume-at 5.5 --flood 30 --flood-from 1 &
peer=$!
for _ in $(seq 50); do [[ -f $tmp/rx.ready ]] && break; sleep 0.1; done
"$keel" run --config "$tmp/keel.toml" --duration 9 --quiet --log "$tmp/run.log" >"$tmp/run.json" 2>"$tmp/run.err"
rc=$?
wait "$peer"
if ((rc == 0)); then ok "keel run --log exits 0"; else nok "keel run --log exits 0 (rc $rc)"; cat "$tmp/run.err"; fi
"$keel" replay "$tmp/run.log" --quiet >"$tmp/replay.json" 2>"$tmp/replay.err"
rc=$?
if ((rc == 0)); then ok "keel replay exits 0"; else nok "keel replay exits 0 (rc $rc)"; cat "$tmp/replay.err"; fi

tap_run $py - "$tmp" "$here" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[2])
import dis_oracle as o
tmp = sys.argv[1]
def load(n):
    return json.loads(open('%s/%s.json' % (tmp, n)).read().strip().splitlines()[-1])
run, rep = load('run'), load('replay')
def ok(c, what):
    print(('ok - ' if c else 'not ok - ') + what)
d = run['dis']
ok(d['freezes'] == 1 and d['resumes'] == 1 and d['acks_sent'] == 2,
   'one freeze, one resume, two acknowledgements (%d, %d, %d)' % (d['freezes'], d['resumes'], d['acks_sent']))
ok(run['sim_time_s'] < run['ticks'] / run['rate_hz'] - 2.5,
   'simulated time stood still while frozen (%.2f s simulated in %d ticks)' % (run['sim_time_s'], run['ticks']))
ok(abs(run['sim_time_s'] - 9.0) < 1e-9,
   '--duration 9 is 9 simulated seconds although 3 s were frozen (sim_time_s %.2f)' % run['sim_time_s'])
pdus = [bytes.fromhex(l.split()[1]) for l in open(tmp + '/rx')]
acks = [p for p in pdus if p[2] == 15]
rows = o.text2pcap_tshark(acks, ['dis.pdu_type', 'dis.acknowledge_flag', 'dis.response_flag', 'dis.request_id',
                                 'dis.entity_id_site', 'dis.entity_id_application'])
got = [(r['dis.acknowledge_flag'][0], r['dis.response_flag'][0], r['dis.request_id'][0]) for r in rows]
ok(got == [('4', '1', '501'), ('3', '1', '502')],
   'tshark: Acknowledge Stop/Freeze then Start/Resume, able to comply, request ids echoed (%s)' % got)
ok(all(r['dis.entity_id_site'] == ['3', '60'] and r['dis.entity_id_application'] == ['4', '70'] for r in rows),
   'acknowledgements from 3:4 to the originator 60:70')
es = [p for p in pdus if p[2] == 1]
app = o.text2pcap_tshark(es, ['dis.appearance', 'dis.timestamp'])
frozen = [r for r in app if int(r['dis.appearance'][0], 16) & (1 << 21)]
ok(len(frozen) >= 2 and len({r['dis.timestamp'][0] for r in frozen}) == 1,
   'heartbeat continues while frozen with the frozen bit and a standing timestamp (%d PDUs)' % len(frozen))
ok(run['dis_remote_entities'] == 2, 'two peers in the contact list')
ok(rep['state_hash'] == run['state_hash'], 'replay state_hash %s == run %s' % (rep['state_hash'], run['state_hash']))
ok(rep.get('replay_diverged') is False, 'replay did not diverge')
ok(rep['dis_remote_entities'] == run['dis_remote_entities'] and
   [r['ecef_m'] for r in rep['dis_remote']] == [r['ecef_m'] for r in run['dis_remote']],
   'replay rebuilds the same contact list, bit for bit')
ok(rep['rejected'] == run['rejected'] and sum(run['rejected'].values()) > 0,
   'replay refuses the same datagrams for the same reasons (%s)' % run['rejected'])
ok(rep['dis']['freezes'] == 1 and rep['dis']['acks_sent'] == 2, 'replay honours the same Stop/Freeze and Start/Resume')
ok('transport' not in rep['dis'], 'replay opens no sockets')
PY
