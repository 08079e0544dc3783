#!/usr/bin/env bash
# `locus paper`: writes every file into --out, summary.json parses with every documented key,
# PNG and SVG files are what they say, report.md mentions each claim; a bad --out is exit 2 with
# nothing written. Usage: paper.sh path/to/locus
set -u
locus="$1"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
fail=0
say() { echo "paper.sh: $*"; fail=1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --- a fresh directory (with a missing parent) ---------------------------------------------------
out="$tmp/new/paper-out"
"$locus" paper --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
[ $rc -eq 0 ] || { say "exit $rc, stderr: $(cat "$tmp/stderr")"; exit 1; }
grep -q "Hess (1983) reproduced" "$tmp/stdout" || say "stdout lacks the header line"
grep -q "fig11.real_root" "$tmp/stdout" || say "stdout lacks the Fig. 11 line"

stems="fig11_inner_locus fig11_inner_locus_detail fig12_outer_locus fig12_outer_locus_detail
       fig12_outer_locus_exact fig6_bode_ap1 fig9_bode_rate_control fig10_bode_displacement table2_pilot_forms
       fig2_time_history_K fig3_time_history_K_over_s"
for s in $stems; do
  for ext in png svg; do
    [ -s "$out/$s.$ext" ] || say "missing or empty $s.$ext"
  done
  # PNG signature: \x89PNG\r\n\x1a\n
  sig=$(head -c 8 "$out/$s.png" | od -An -tx1 | tr -d ' \n')
  [ "$sig" = "89504e470d0a1a0a" ] || say "$s.png has signature '$sig'"
  grep -q "<svg" "$out/$s.svg" || say "$s.svg has no <svg element"
  grep -q "]($s.png)" "$out/report.md" || say "report.md does not embed $s.png"
done
# Fig. 12 with the exact delay: the row-6 crossing (1.13438 rad/s at K_e = 3.11783 for K_v = 1)
# labelled with its gain as the model names it, Pade(3) dashed with one key entry.
python3 - "$out/fig12_outer_locus_exact.svg" <<'PY' || say "fig12_outer_locus_exact.svg lacks its labels"
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
texts = ["".join(t.itertext()).strip() for t in root.iter("{http://www.w3.org/2000/svg}text")]
for want in ["Ke = 3.118", "Padé(3)", "exact delay"]:
    assert want in texts, (want, texts)
assert texts.count("Padé(3)") == 1, texts
PY
grep -q "first j omega crossing 1.13438 rad/s at K_e = 3.11783" "$out/report.md" ||
  say "report.md lacks the exact-delay crossing of Fig. 12"
[ -s "$out/report.md" ] || say "missing report.md"
[ -s "$out/summary.json" ] || say "missing summary.json"
# Nothing else: no staging directory left beside or inside.
extra=$(ls -A "$out" | grep -v -E '\.(png|svg)$|^report\.md$|^summary\.json$')
[ -z "$extra" ] || say "unexpected files in $out: $extra"
left=$(ls -A "$tmp/new" | grep -v '^paper-out$')
[ -z "$left" ] || say "left beside the output: $left"

# --- summary.json: every key, complex numbers as {re, im} ----------------------------------------
"$py" - "$out/summary.json" "$out/report.md" <<'EOF' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
report = open(sys.argv[2]).read()
bad = []
def need(obj, path):
    cur = obj
    for k in path.split("/"):
        if not isinstance(cur, dict) or k not in cur:
            bad.append("missing " + path)
            return None
        cur = cur[k]
    return cur
def cx(z, what):
    if not (isinstance(z, dict) and set(z) == {"re", "im"}):
        bad.append(what + " is not {re, im}: " + repr(z))
poles = need(j, "fig11/closed_loop_poles")
if poles is not None:
    if len(poles) != 3: bad.append("fig11 has %d poles" % len(poles))
    for p in poles: cx(p, "fig11 pole")
rr = need(j, "fig11/real_root")
if rr is not None and abs(rr - (-0.430050640227)) > 1e-9: bad.append("real_root %r" % rr)
for k in ["fig12/vehicle", "fig12/delay_model", "fig12/jw_crossings", "instability",
          "ap1/crossover_rad_s", "ap1/phase_margin_deg", "rate_control/gain_margin",
          "rate_control/phase_margin_deg", "table2/k0", "table2/k1", "table2/k2",
          "instability/ks_idealisation/crossing_omega_rad_s",
          "instability/lag_for_flight_test/T_lag_s",
          "instability/gain_for_flight_test/K_v_at_table1_K_e",
          "instability/gain_for_flight_test/pole", "instability/crossover_model",
          "time_histories/fig2/u_mean_frequency_rad_s",
          "time_histories/fig3/u_mean_frequency_rad_s", "time_histories/claim_agrees"]:
    need(j, k)
xs = j.get("fig12", {}).get("jw_crossings", [])
if not xs: bad.append("fig12 has no jw crossings")
for c in xs:
    if set(c) != {"omega_rad_s", "gain"}: bad.append("crossing keys %r" % sorted(c))
if xs and abs(min(c["omega_rad_s"] for c in xs) - 1.134383319550891) > 1e-5:
    bad.append("first crossing %r" % min(c["omega_rad_s"] for c in xs))
if not str(j.get("fig12", {}).get("delay_model", "")).startswith("pade:"):
    bad.append("delay_model %r" % j.get("fig12", {}).get("delay_model"))
cx(j.get("instability", {}).get("gain_for_flight_test", {}).get("pole"), "oscillation pole")
cm = j.get("instability", {}).get("crossover_model", [])
if not cm or abs(cm[0]["tau_e_s"] - 1.9634954084936207) > 1e-9:
    bad.append("crossover-model delay %r" % (cm[0] if cm else None))
claims = j.get("claims", [])
if len(claims) < 14: bad.append("only %d claims" % len(claims))
for c in claims:
    for k in ["id", "claim", "paper", "computed", "assumption", "tolerance", "verdict"]:
        if not c.get(k): bad.append("claim %s lacks %s" % (c.get("id"), k))
    if c.get("verdict") not in ("agree", "disagree", "gap"):
        bad.append("claim %s verdict %r" % (c.get("id"), c.get("verdict")))
    if ("`%s`" % c.get("id")) not in report: bad.append("report.md does not mention " + str(c.get("id")))
    if c.get("claim", "@") not in report: bad.append("report.md lacks the words of " + str(c.get("id")))
files = j.get("files", [])
if "report.md" not in files or "summary.json" not in files: bad.append("files %r" % files)
import os, xml.etree.ElementTree as ET
for f in files:
    if f.endswith(".svg"):
        try:
            root = ET.parse(os.path.join(os.path.dirname(sys.argv[1]), f)).getroot()
            if root.tag != "{http://www.w3.org/2000/svg}svg": bad.append(f + ": root is " + root.tag)
        except ET.ParseError as e:
            bad.append(f + ": not well-formed XML: " + str(e))
for b in bad: print("paper.sh: summary.json: " + b)
sys.exit(1 if bad else 0)
EOF

# --- an existing directory: files replaced, other files kept -------------------------------------
echo keep >"$out/other.txt"
"$locus" paper --out "$out" >/dev/null 2>"$tmp/stderr" || say "second run failed: $(cat "$tmp/stderr")"
[ "$(cat "$out/other.txt" 2>/dev/null)" = keep ] || say "a second run removed other.txt"
n=$(ls -A "$tmp/new" | wc -l)
[ "$n" -eq 1 ] || say "staging left behind after the second run: $(ls -A "$tmp/new")"

# --- bad --out: exit 2, nothing written ----------------------------------------------------------
echo x >"$tmp/regular"
msg=$(mktemp -d)
trap 'rm -rf "$tmp" "$msg"' EXIT
before=$(cd "$tmp" && find . | sort)
for bad in "$tmp/regular" "$tmp/regular/sub" "$tmp/regular/sub/deeper"; do
  "$locus" paper --out "$bad" >"$msg/o" 2>"$msg/e"
  rc=$?
  [ $rc -eq 2 ] || say "--out $bad: exit $rc (want 2)"
  grep -q -- "--out" "$msg/e" || say "--out $bad: message does not name --out: $(cat "$msg/e")"
  [ -s "$msg/o" ] && say "--out $bad: printed to stdout: $(cat "$msg/o")"
done
after=$(cd "$tmp" && find . | sort)
[ "$before" = "$after" ] || say "bad --out wrote something: $(diff <(echo "$before") <(echo "$after"))"
[ "$(cat "$tmp/regular")" = x ] || say "bad --out changed the regular file"

"$locus" paper --out "$tmp/gain0" --fig7-gain 0 >/dev/null 2>"$msg/e"
rc=$?
[ $rc -eq 2 ] || say "--fig7-gain 0: exit $rc (want 2)"
grep -q -- "--fig7-gain" "$msg/e" || say "--fig7-gain 0: message does not name it: $(cat "$msg/e")"
[ -e "$tmp/gain0" ] && say "--fig7-gain 0 wrote $tmp/gain0"

"$locus" paper --out "" >/dev/null 2>"$msg/e"
rc=$?
[ $rc -eq 2 ] || say "--out '': exit $rc (want 2)"

# --- a failure while writing (no gnuplot on PATH): exit 1, nothing left behind ------------------
env PATH=/nonexistent "$locus" paper --out "$tmp/failing/parents/out" >"$msg/o" 2>"$msg/e"
rc=$?
[ $rc -eq 1 ] || say "without gnuplot: exit $rc (want 1): $(cat "$msg/e")"
[ -e "$tmp/failing" ] && say "without gnuplot: left $(cd "$tmp" && find failing)"

[ $fail -eq 0 ] && echo "paper.sh: ok"
exit $fail
