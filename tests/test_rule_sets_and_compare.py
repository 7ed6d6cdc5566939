"""Rule-set selection, user rule files, overrides, 'eurocheck rules' and 'eurocheck compare'."""

import json
import textwrap

import pytest
from click.testing import CliRunner

from eurocheck import analysis
from eurocheck.checks import selection
from eurocheck.checks.evaluate import FAIL, NOT_APPLICABLE, NOT_EVALUATED, PASS, evaluate
from eurocheck.cli import check, compare_command, rules
from eurocheck.config.loader import load
from conftest import EXAMPLES, MINIMAL, ROOT, SHARES_EXAMPLE_ANALYSES

USER_RULES = """
[ruleset]
id = "OWN"
title = "Our client's extra limits"
standard = "Client specification 12"

[[rules]]
id = "OWN.deck-acceleration"
clause = "4.2"
title = "Client deck acceleration limit"
quantity = "deck_acceleration_z"
comparator = "<="
limit = "0.5 m/s^2"
source = "client specification 12, 4.2"
confidence = "verify"
"""


def test_rules_command_lists_every_shipped_rule(tmp_path):
    out = tmp_path / "rules.json"
    run = CliRunner().invoke(rules, ["--json", str(out)])
    assert run.exit_code == 0, run.output
    listed = {r["id"] for rs in json.loads(out.read_text())["rule_sets"] for r in rs["rules"]}
    shipped = {r.id for rs in selection.shipped_rule_sets().values() for r in rs.rules}
    assert listed == shipped
    assert {"EN1990-A2", "D51-proposal", "UIC776-2", "PN-SCB", "EN14363", "Messina-runnability"} <= set(selection.shipped_rule_sets())
    assert CliRunner().invoke(rules, ["NOPE"]).exit_code == 2


def test_sets_user_rules_and_override(write_toml, tmp_path):
    (tmp_path / "own.toml").write_text(USER_RULES)
    text = MINIMAL + textwrap.dedent(
        """
        [rules]
        sets = ["EN1990-A2", "UIC776-2"]
        files = ["own.toml"]
        [[rules.override]]
        rule = "EN1990-A2.deck-acceleration.ballasted"
        limit = "30 m/s^2"
        reason = "national annex (test)"
        """
    )
    case = load(write_toml(text))
    rule_sets = selection.select(case)
    assert [rs.id for rs in rule_sets] == ["EN1990-A2", "UIC776-2", "OWN"]
    results = {c.rule.id: c for c in evaluate(rule_sets, analysis.run(case))}
    overridden = results["EN1990-A2.deck-acceleration.ballasted"]
    assert overridden.limit == 30.0 and "national annex (test)" in overridden.rule.override and overridden.status == PASS
    assert results["OWN.deck-acceleration"].rule.origin == "user" and results["OWN.deck-acceleration"].status == FAIL
    json_path = tmp_path / "r.json"
    run = CliRunner().invoke(check, [str(case.path), "--json", str(json_path), "--out", str(tmp_path)])
    assert run.exit_code == 1
    assert "[override:" in run.output and "[custom" in run.output  # marks on the terminal table
    records = {r["id"]: r for r in json.loads(json_path.read_text())["checks"]}
    assert "national annex (test)" in records["EN1990-A2.deck-acceleration.ballasted"]["override"]
    assert records["OWN.deck-acceleration"]["origin"] == "user" and records["OWN.deck-acceleration"]["rule_set"] == "OWN"


@pytest.mark.parametrize(
    "extra, key, found",
    [
        ('[rules]\nsets = ["EN-NOPE"]\n', "rules.sets[0]", "'EN-NOPE'"),
        ('[rules]\nfiles = ["missing.toml"]\n', "rules.files[0]", "cannot read"),
        ('[[rules.override]]\nrule = "nope"\nlimit = "1 m/s^2"\nreason = "x"\n', "rules.override[0].rule", "'nope'"),
        ('[[rules.override]]\nrule = "EN1990-A2.deck-acceleration.ballasted"\nlimit = "1 mm"\nreason = "x"\n', "rules.override[0].limit", "has dimension"),
        ('[[rules.override]]\nrule = "EN1990-A2.deck-acceleration.ballasted"\nlimit = "1 m/s^2"\n', "rules.override[0].reason", "missing"),
    ],
)
def test_rule_choice_mistakes(write_toml, extra, key, found):
    path = write_toml(MINIMAL + extra)
    run = CliRunner().invoke(check, [str(path), "--no-pdf"])
    assert run.exit_code == 2
    text = " ".join(run.output.split())
    assert f"[{key}]" in text and found in text


def test_bad_user_rule_file_names_file_and_rule(write_toml, tmp_path):
    (tmp_path / "own.toml").write_text(USER_RULES.replace('"deck_acceleration_z"', '"deck_jerk"'))
    run = CliRunner().invoke(check, [str(write_toml(MINIMAL + '[rules]\nfiles = ["own.toml"]\n')), "--no-pdf"])
    assert run.exit_code == 2
    text = " ".join(run.output.split())
    assert "own.toml" in text and "'OWN.deck-acceleration'" in text and "unknown quantity 'deck_jerk'" in text


def test_compare_d51_under_eurocode_and_the_d51_proposal(tmp_path):
    """InBridge4EU D5.1 (seed 002), section 6.2: dropping the ballastless 5 m/s2 limit turns the 25 m
    bridge's FAIL into a verdict that rests on the derailment criteria (TTBI), NOT VERIFIED here."""
    out = tmp_path / "c.json"
    run = CliRunner().invoke(
        compare_command, [str(ROOT / "examples/d51-slab-25m/bridge.toml"), "--sets", "EN1990-A2", "--sets", "D51-proposal", "--out", str(tmp_path), "--json", str(out)]
    )
    assert run.exit_code == 1, run.output
    doc = json.loads(out.read_text())
    assert doc["mode"] == "rule_sets" and doc["verdict"] == "FAIL"
    assert [c["verdict"] for c in doc["columns"]] == ["FAIL", "NOT VERIFIED"]
    assert len(doc["results"]) == 2 and doc["results"][0]["envelopes"] == doc["results"][1]["envelopes"]
    assert (tmp_path / "bridge-comparison.pdf").read_bytes()[:5] == b"%PDF-"
    unloading = [c for r in doc["rows"] for c in r["cells"] if c and c["id"] == "D51.unloading"][0]
    assert unloading["status"] == NOT_EVALUATED and "ttbi" in unloading["reason"]


def test_compare_scb_under_pn_and_eurocode(tmp_path):
    """SCB-15 (seed 003): the PN dead-load deflection window of Table 8 (2.2 to 10.5 mm) is met,
    the EN 1990 A2 and UIC 776-2 deck-acceleration limits are not."""
    out = tmp_path / "c.json"
    run = CliRunner().invoke(
        compare_command,
        [str(ROOT / "examples/scb-15/bridge.toml"), "--sets", "PN-SCB", "--sets", "EN1990-A2", "--sets", "UIC776-2", "--no-pdf", "--json", str(out)],
    )
    assert run.exit_code == 1, run.output
    doc = json.loads(out.read_text())
    cells = {c["id"]: c for r in doc["rows"] for c in r["cells"] if c}
    dead = cells["PN.dead-load-deflection.max"]
    assert dead["status"] == PASS and dead["limit"] == pytest.approx(10.5) and 5.0 < dead["value"] < 5.6
    assert cells["PN.dead-load-deflection.min"]["limit"] == pytest.approx(2.2)
    assert cells["UIC776-2.deck-acceleration"]["status"] == FAIL and cells["UIC776-2.deck-acceleration"]["limit"] == pytest.approx(3.43)
    assert cells["PN.deflection.L800"]["status"] == PASS and cells["PN.deflection.L800"]["limit"] == pytest.approx(18.75)
    # the deck-twist rule needs rail-level shapes, which the beam model has not
    assert cells["EN1990-A2.deck-twist"]["status"] == NOT_EVALUATED


def test_compare_variants_of_one_file(tmp_path):
    out = tmp_path / "v.json"
    run = CliRunner().invoke(compare_command, [str(ROOT / "examples/viaduct-25m/bridge.toml"), "--no-pdf", "--json", str(out)])
    # the example gives torsion and deck-end data, so every column can earn PASS
    assert run.exit_code == 0, run.output
    doc = json.loads(out.read_text())
    assert [c["verdict"] for c in doc["columns"]] == ["PASS", "PASS", "PASS"]
    names = [c["name"] for c in doc["columns"]]
    assert names == ["bridge", "damping 1.5 %", "stiffer deck, n0 = 7 Hz"]
    base, damped, stiff = (c["key_responses"] for c in doc["columns"])
    assert damped["damping_ratio"] == 0.015 and damped["deck_acceleration_max"] < base["deck_acceleration_max"]
    assert stiff["n0_Hz"] == pytest.approx(7.0, rel=1e-3)
    assert doc["columns"][1]["variant_changes"] == ["bridge.damping = 1.5 %"]


def test_variant_mistake_names_the_variant(write_toml):
    path = write_toml(MINIMAL + '[[variants]]\nname = "bad"\nset = { "bridge.span" = "20 kg" }\n')
    run = CliRunner().invoke(compare_command, [str(path), "--no-pdf"])
    assert run.exit_code == 2
    assert "[variants[0] (bad): bridge.span] expected a span between 1 m and 3500 m (a length" in " ".join(run.output.split())


@SHARES_EXAMPLE_ANALYSES
def test_every_shipped_rule_is_evaluated_by_an_example(shared_example_analyses):
    """Each shipped rule gives PASS or FAIL on at least one example, unless its response needs a
    solver this version lacks: then it is NOT EVALUATED, with the reason, on every example."""
    verdicts: dict[str, set] = {}
    reasons: dict[str, set] = {}
    shipped = list(selection.shipped_rule_sets().values())
    for folder in EXAMPLES:
        result = analysis.run(load(folder / "bridge.toml"))
        for c in evaluate(shipped, result):
            verdicts.setdefault(c.rule.id, set()).add(c.status)
            if c.status == NOT_EVALUATED:
                reasons.setdefault(c.rule.id, set()).add(c.reason)
    for rule_id, statuses in verdicts.items():
        if statuses & {PASS, FAIL}:
            continue
        assert statuses <= {NOT_EVALUATED, NOT_APPLICABLE}, rule_id
        # what this version cannot give yet: a feature, the 3D model, or a 3D result converged in time
        missing = ("not in this version", 'ttbi.model = "3d"', "analysis.method = 'ttbi'", "not converged in time")
        assert any(m in r for r in reasons.get(rule_id, ()) for m in missing), (rule_id, reasons.get(rule_id))
    evaluated = {r for r, s in verdicts.items() if s & {PASS, FAIL}}
    assert {
        "EN1990-A2.deck-acceleration.ballasted",
        "EN1990-A2.deck-acceleration.ballastless",
        "EN1990-A2.deck-twist",
        "EN1990-A2.comfort-deflection",
        "EN1990-A2.comfort-carbody-acceleration",
        "UIC776-2.deflection.L1700",
        "PN.dead-load-deflection.max",
        "PN.uls.steel-stress",
        "D51.unloading",
        "EN14363.unloading",
    } <= evaluated


def test_national_annex_value_against_the_recommended_one(write_toml, tmp_path):
    """A variant may change a limit: the same bridge with the recommended 3.5 m/s2 and with a
    (hypothetical) national annex value side by side; the responses are identical."""
    text = MINIMAL + textwrap.dedent(
        """
        [[variants]]
        name = "national annex"
        set = { "rules.override" = [{ rule = "EN1990-A2.deck-acceleration.ballasted", limit = "50 m/s^2", reason = "NA (test)" }] }
        """
    )
    out = tmp_path / "na.json"
    run = CliRunner().invoke(compare_command, [str(write_toml(text)), "--no-pdf", "--json", str(out)])
    doc = json.loads(out.read_text())
    acc = next(r for r in doc["rows"] if "deck-acceleration" in r["id"])
    recommended, annex = acc["cells"]
    assert recommended["limit"] == 3.5 and annex["limit"] == 50.0 and annex["override"].endswith("(NA (test))")
    assert recommended["value"] == annex["value"]
    assert run.exit_code == (0 if doc["verdict"] == "PASS" else 1)


def test_compare_needs_something_to_compare(write_toml):
    run = CliRunner().invoke(compare_command, [str(write_toml(MINIMAL)), "--no-pdf", "--sets", "EN1990-A2"])
    assert run.exit_code == 2 and "two or more different rule sets" in " ".join(run.output.split())


def test_compare_several_input_files(tmp_path):
    """Two D5.1 bridges side by side: columns named after their folders, each with its own verdict."""
    out = tmp_path / "two.json"
    # d51-slab-20m would bring its [[variants]] column too
    files = [str(ROOT / "examples" / name / "bridge.toml") for name in ("d51-slab-25m", "d51-slab-30m")]
    run = CliRunner().invoke(compare_command, [*files, "--no-pdf", "--json", str(out)])
    assert run.exit_code == 1, run.output
    doc = json.loads(out.read_text())
    assert doc["mode"] == "variants"
    assert [c["name"] for c in doc["columns"]] == ["d51-slab-25m/bridge", "d51-slab-30m/bridge"]
    assert [c["key_responses"]["deck_acceleration_train"] for c in doc["columns"]] == ["HSLM-A3", "HSLM-A9"]
