#!/usr/bin/env bash
# Hostile DIS traffic over real UDP into a real `keel run --dds --log` (issue 15 items 1,
# 8, 10, 16, 17), then `keel replay` of its log, with keel-listen on remote_entities:
#  - an Entity State whose marking is not valid UTF-8 (53 c4 4c, character set 1): the run,
#    the replay and keel-listen all exit 0 with the marking escaped ("S\xc4L") and its
#    declared character set reported (before: exit 134 writing the summary);
#  - a location of 1e308 m: refused as dis.out_of_bounds naming the field;
#  - a header length shorter than the datagram: dis.length_mismatch (not unknown_version);
#  - Stop/Freeze from a sender that is not [dis] simulation_manager: refused, Keel runs on;
#  - one entity stops: it times out and keel-listen prints a disposal, never an all-zero
#    sample.
# tshark judges the hostile datagrams (they are what this script says they are).
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 18  # 3 exits, 15 judged from the outputs
T=$(dds_tmp)
here=$(cd "$(dirname "$0")" && pwd)
py=/usr/bin/python3
read -r p_keel p_out < <($py "$here/free_ports.py" 2)
cat >"$T/keel.toml" <<CONF
[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[world]
origin_lat_deg = 36.9
origin_lon_deg = -75.0
[dis]
exercise = 9
site = 3
application = 4
entity = 5
heartbeat_s = 1.0
timeout_multiplier = 1.5
simulation_manager = [60, 70]
address = "127.0.0.1:$p_out"
listen = "127.0.0.1:$p_keel"
[dds]
remote_entities_per_tick = 4
CONF

"$KEEL_BIN/keel-listen" --topic remote_entities --timeout 14 >"$T/re.jsonl" 2>"$T/listen.err" &
kl=$!
DDS_PIDS+=("$kl")
"$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --quiet --duration 9 --log "$T/run.log" \
  >"$T/run.json" 2>"$T/run.err" &
kr=$!
DDS_PIDS+=("$kr")
# The sender starts once keel is up (its DDS line is printed just before the kernel runs).
for _ in $(seq 100); do grep -q "dds on domain" "$T/run.err" 2>/dev/null && break; sleep 0.1; done
# The sender outlasts the run (60:70:1 is in the contact list at exit); 60:70:4 stops at 2 s.
$py "$here/dis_hostile.py" --to "$p_keel" --seconds 12 --brief 2 --out "$T/sent.hex" &
DDS_PIDS+=("$!")
wait "$kr"
rc=$?
if ((rc == 0)); then ok "keel run exits 0 with a non-UTF-8 marking in its contact list"
else not_ok "keel run exits 0 (rc $rc)"; tail -5 "$T/run.err"; fi
"$KEEL_BIN/keel" replay "$T/run.log" --quiet >"$T/replay.json" 2>"$T/replay.err"
rc=$?
if ((rc == 0)); then ok "keel replay of its log exits 0"
else not_ok "keel replay exits 0 (rc $rc)"; tail -5 "$T/replay.err"; fi
wait "$kl"
rc=$?
check "keel-listen --topic remote_entities exits 0 (rc=$rc)" test "$rc" -eq 0

tap_run $py - "$T" "$here" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[2])
import dis_oracle as o
T = sys.argv[1]
def ok(c, what):
    print(('ok - ' if c else 'not ok - ') + what)
def last_json(name):
    try:
        return json.loads(open('%s/%s' % (T, name)).read().strip().splitlines()[-1])
    except Exception as e:  # noqa: BLE001
        return {'error': repr(e)}
sent = [bytes.fromhex(l) for l in open(T + '/sent.hex')]
rows = o.text2pcap_tshark(sent[:2], ['dis.pdu_type', 'dis.entity_id_entity', 'dis.entity_marking_character_set',
                                     'dis.entity_location.x'])
ok(len(rows) == 2 and rows[0]['dis.pdu_type'] == ['1'] and rows[0]['dis.entity_marking_character_set'][:1] == ['1']
   and sent[0][129:132] == b'\x53\xc4\x4c',
   'tshark: the first datagram is an Entity State, character set 1, marking bytes 53 c4 4c (%s)' % rows[:1])
ok(len(rows) == 2 and rows[1]['dis.entity_location.x'] and float(rows[1]['dis.entity_location.x'][0]) > 1e307,
   'tshark: the second is an Entity State at x = %s m' % (rows[1]['dis.entity_location.x'] if len(rows) > 1 else '?'))
for name in ('run', 'replay'):
    s = last_json(name + '.json')
    rem = {tuple(r['id']): r for r in s.get('dis_remote', [])}
    e = rem.get((60, 70, 1))
    ok(e is not None and e['marking'] == 'S\\xc4L' and e['marking_charset'] == 1
       and e['marking_charset_name'] == 'ASCII',
       '%s summary: 60:70:1 marking escaped "S\\xc4L", character set 1 (ASCII) (%s)' % (name, e and e['marking']))
    ok((60, 70, 2) not in rem and (60, 70, 3) not in rem, '%s: the 1e308 m and short-header entities are not contacts' % name)
    rej = s.get('rejected', {})
    ok(rej.get('dis.out_of_bounds', 0) >= 1 and rej.get('dis.length_mismatch', 0) >= 1 and
       rej.get('dis.siman_refused', 0) >= 1 and 'dis.unknown_version' not in rej,
       '%s: refused by reason: out_of_bounds, length_mismatch, siman_refused, no unknown_version (%s)' % (name, rej))
    d = s.get('dis', {})
    ok(d.get('freezes', -1) == 0 and d.get('acks_sent', -1) == 0 and d.get('siman_refused', 0) >= 1,
       '%s: no freeze and no Acknowledge for the non-manager Stop/Freeze' % name)
run, rep = last_json('run.json'), last_json('replay.json')
ok(run.get('sim_time_s', 0) > 8.9, 'keel was never frozen (sim_time_s %s of 9)' % run.get('sim_time_s'))
ok(rep.get('state_hash') == run.get('state_hash') and rep.get('replay_diverged') is False,
   'replay state_hash %s == run %s' % (rep.get('state_hash'), run.get('state_hash')))
err = open(T + '/run.err').read()
ok('ES location: beyond 1.1 Earth radii' in err, 'the refusal event names the PDU field (ES location)')
lines = [json.loads(l) for l in open(T + '/re.jsonl') if l.strip()]
samples = [l for l in lines if 'pos_ecef_m' in l and (l['site'], l['application'], l['entity']) == (60, 70, 1)]
ok(samples and all(l['marking'] == 'S\\xc4L' and l['marking_charset'] == 1 for l in samples),
   'keel-listen: %d samples of 60:70:1, marking "S\\xc4L", character set 1' % len(samples))
disposed = [l for l in lines if l.get('disposed')]
zeros = [l for l in lines if 'pos_ecef_m' in l and l['pos_ecef_m'] == [0, 0, 0]]
ok(any((l['site'], l['application'], l['entity']) == (60, 70, 4) for l in disposed) and not zeros,
   'keel-listen prints the timed-out entity as a disposal (%s), no all-zero sample (%d)' % (disposed, len(zeros)))
PY
