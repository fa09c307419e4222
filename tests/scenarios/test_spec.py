from __future__ import annotations

import copy

import pytest
import yaml

from measurements.config import ConfigError
from scenarios.registry import SCENARIO_DIR, find_scenario, known_scenarios
from scenarios.spec import load_scenario, scenario_from_dict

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
    gates = {(g.variant, g.metric, g.truth): g.threshold for g in sc.gates}
    assert gates[("ekf", "rmse_m.x", "paper")] == 3.57 and gates[("ekf", "rmse_m.z", "paper")] == 0.55  # Table 2
    assert gates[("ekf", "rmse_m.x", "true")] == 4.01  # the ideal-VO ceiling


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
        # issue 10: names that become paths, and every check that used to fail after the whole run
        (lambda d: d.update(name="../../escaped"), r"name: '../../escaped' is not a safe name"),
        (lambda d: d.update(name=".hidden"), r"name: '.hidden' is not a safe name"),
        (lambda d: d.update(name="a" * 5000), r"name: 5000 characters, at most 64 allowed"),
        (lambda d: d.update(mission="ci_outage"), r"mission: expected a mapping such as \{preset: NAME\}, got str"),
        (lambda d: d.update(world={"render": {"cache_dir": "/etc"}}), r"world\.render\.cache_dir: '/etc' must be"),
        (lambda d: d.update(world={"render": {"cache_dir": ".cache/../x"}}), r"world\.render\.cache_dir"),
        (
            lambda d: d["timeline"][0].update(t0_s=800.0, t1_s=None),
            r"timeline\[0\]\.t0_s: 800.0 s is after the end",
        ),
        (
            lambda d: d["timeline"].extend(
                [
                    {"type": "gps_outage", "t0_s": 100.0, "t1_s": 200.0},
                    {"type": "gps_outage", "t0_s": 150.0, "t1_s": 300.0},
                ]
            ),
            r"timeline\[2\]: this gps_outage overlaps timeline\[1\]",
        ),
        (lambda d: d["gates"][0].update(metric="rmse_m.w"), r"gates\[0\]\.metric: 'rmse_m\.w' is not a number"),
        (lambda d: d["gates"][0].update(ratio_to=d["gates"][0]["variant"]), r"gates\[0\]\.ratio_to: .*own variant"),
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


def test_a_name_is_looked_up_a_path_is_taken_as_given(tmp_path, monkeypatch) -> None:
    assert find_scenario("ci_outage") == SCENARIO_DIR / "ci_outage.yaml"
    with pytest.raises(ConfigError, match="no such scenario file"):
        find_scenario("../scenarios/ci_outage")  # once resolved under scenarios/
    with pytest.raises(ConfigError, match="cannot read: File name too long"):
        find_scenario("a" * 5000 + ".yaml")
    with pytest.raises(ConfigError, match=r"unknown scenario 'a{77}\.\.\.'; known"):
        find_scenario("a" * 5000)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine").write_text("name: mine\nmission: {preset: ci_low_altitude}\n")
    with pytest.raises(ConfigError, match=r"unknown scenario 'mine' \(for the file, give ./mine\)"):
        find_scenario("mine")
    assert find_scenario("./mine").resolve() == (tmp_path / "mine").resolve()


def test_binary_and_unreadable_files_are_one_line_errors(tmp_path) -> None:
    path = tmp_path / "bin.yaml"
    path.write_bytes(b"\x7fELF\x02\x01\x01\x00" + bytes(range(256)))
    with pytest.raises(ConfigError, match=r"bin\.yaml: not a text \(UTF-8\) file: byte \d+ is 0x"):
        load_scenario(str(path))
    path.write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML") as e:
        load_scenario(str(path))
    assert "\n" not in str(e.value)


def test_the_planned_duration_is_the_flown_one() -> None:
    """The load-time check's duration (the planner's, 50 Hz) is within the 1 s margin of the flown flight's."""
    from sim_world.trajectory import _Planner, planned_duration_s

    mission = load_scenario("ci_outage").sim.mission
    flown = (len(_Planner(mission, 1.0 / 500.0).run()[4]) - 1) / 500.0  # the controller-rate plan
    assert abs(planned_duration_s(mission) - flown) < 0.1


def test_user_scenario_file(tmp_path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text("name: mine\nmission: {preset: ci_low_altitude}\nvariants: [ekf_no_vo]\n")
    sc = load_scenario(str(path))
    assert sc.name == "mine" and sc.variants == ("ekf_no_vo",)
    path.write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_scenario(str(path))


def test_the_library_defaults_are_what_the_scenarios_fly() -> None:
    """One source of defaults (issue 12): the harness adds only its airframe's in-flight IMU inflation to
    ``EkfConfig()`` and nothing to ``VoConfig()``; a scenario without its own blocks flies exactly that."""
    from estimator.config import load_ekf_config
    from estimator.vo.config import VoConfig
    from scenarios.registry import read_scenario_file
    from scenarios.spec import harness_tuning

    tuning = harness_tuning()
    assert tuning == {"estimator": {"imu": {"in_flight_inflation": tuning["estimator"]["imu"]["in_flight_inflation"]}}}
    plain = [n for n in known_scenarios() if not {"estimator", "vo"} & set(read_scenario_file(find_scenario(n)))]
    assert "ci_outage" in plain and "gps_outage_500s" in plain
    for name in plain:
        sc = load_scenario(name)
        assert sc.vo == VoConfig() and sc.estimator == load_ekf_config(tuning["estimator"], "estimator"), name
