from __future__ import annotations

import copy

import pytest
import yaml

from measurements.config import ConfigError
from scenarios.spec import load_scenario, scenario_from_dict
from sim_world.spec import SCENARIO_DIR, find_scenario, known_scenarios

REQUIRED = {
    "gps_outage_500s", "gps_outage_300s", "high_altitude", "low_altitude", "vo_pseudo_absolute",
    "gps_multipath", "repetitive_texture", "ci_outage", "ci_low_altitude", "ci_high_altitude",
}  # fmt: skip


def _base() -> dict:
    return yaml.safe_load((SCENARIO_DIR / "gps_outage_500s.yaml").read_text())


def test_every_scenario_file_loads() -> None:
    assert set(known_scenarios()) >= REQUIRED
    for name in known_scenarios():
        sc = load_scenario(name)
        assert sc.name == name and sc.variants


def test_gps_outage_500s_is_the_papers_flight() -> None:
    sc = load_scenario("gps_outage_500s")
    assert sc.sim.mission.name == "paper_flight"
    assert [(e.type, e.t0_s) for e in sc.sim.timeline] == [("gps_outage", 500.0)]
    gates = {(g.variant, g.metric): g.threshold for g in sc.gates}
    assert gates[("ekf", "rmse_m.x")] == 3.57 and gates[("ekf", "rmse_m.z")] == 0.55


def test_seed_override() -> None:
    assert load_scenario("ci_outage", seed=11).sim.seed == 11


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d.update(colour="red"), r"colour: unknown key; allowed keys: .*mission"),
        (lambda d: d["mission"].update(speeed=3), r"mission\.speeed: unknown key"),
        (lambda d: d.update(sensors={"imu": {"preset": "nope"}}), r"sensors\.imu.*nope.*allowed presets"),
        (lambda d: d.update(sensors={"imu": {"gyro": 1}}), r"sensors\.imu\.gyro: unknown key"),
        (lambda d: d.update(sensors={"lidar": {}}), r"sensors\.lidar: unknown key; allowed keys: .*camera"),
        (lambda d: d.update(sensors={"camera": {"fx_px": -1}}), r"sensors\.camera\.fx_px: -1.0 is out of range"),
        (lambda d: d["timeline"].append({"type": "gps_jam", "t0_s": 1}), r"timeline\[1\]\.type: 'gps_jam'"),
        (lambda d: d.update(variants=["ekf", "kalman"]), r"variants\[1\]: 'kalman' is not allowed; allowed"),
        (lambda d: d["gates"][0].update(window="gps_outage_7"), r"gates\[0\]\.window: 'gps_outage_7'.*windows"),
        (lambda d: d["gates"][0].update(variant="vo_only"), r"gates\[0\]\.variant: 'vo_only' is not a variant"),
        (lambda d: d.update(estimator={"gps": {"gate_quantile": 2}}), r"estimator\.gps\.gate_quantile: 2.0 is out"),
        (lambda d: d.update(vo={"no_such": 1}), r"vo\.no_such: unknown key"),
        (lambda d: d.update(seed=-1), r"seed: expected a non-negative integer"),
        (lambda d: d.pop("mission"), r"mission: required key is missing"),
    ],
)
def test_malformed_scenario_names_the_bad_key(edit, message: str) -> None:
    data = copy.deepcopy(_base())
    edit(data)
    with pytest.raises(ConfigError, match=message):
        scenario_from_dict(data)


def test_unknown_scenario_lists_the_known_ones(tmp_path) -> None:
    with pytest.raises(ConfigError, match=r"unknown scenario 'nope'; known scenarios: .*gps_outage_500s"):
        find_scenario("nope")
    with pytest.raises(ConfigError, match="no such scenario file"):
        find_scenario(str(tmp_path / "missing.yaml"))


def test_user_scenario_file(tmp_path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text("name: mine\nmission: {preset: ci_low_altitude}\nvariants: [ekf_no_vo]\n")
    sc = load_scenario(str(path))
    assert sc.name == "mine" and sc.variants == ("ekf_no_vo",)
    path.write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_scenario(str(path))
