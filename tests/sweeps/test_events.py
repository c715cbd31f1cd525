"""Sweeps you can trust: every singularity on the path found, no failure reported as clean.

Each expected value is derived in the test from the geometry of the model (its README gives the
dimensions), never from what the code printed.
"""

import json
import math

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.cli.main import main
from urdfscrew.formats.models import example_robot_data_robots

Y = np.array([0.0, 1.0, 0.0])


def dist_to_line(point, direction, p):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    w = np.asarray(p, float) - np.asarray(point, float)
    return float(np.linalg.norm(w - (w @ d) * d))


# --------------------------------------------------------------------------------------------
# 3-PRS (models/3prs): actuators (σ, 0, 0). With P2 = P3 = 0 the vertices A2, A3 stay put, so
# the platform hinges about the line A2A3 (along y through G = (−rp/2, 0, h)) and limb 1 is a
# planar four-bar: |G R1| = l + 3 rp / 2 is the fold, at σ* = h − √((l + 3rp/2)² − (rb + rp/2)²)
# (rb 0.3, rp 0.15, h 0.2, l = 0.25): σ* = 0.2 − 0.05 √34. Past it the legs cannot reach.
# --------------------------------------------------------------------------------------------
RB, RP, H, L_LEG = 0.3, 0.15, 0.2, 0.25
SIGMA_FOLD = H - math.sqrt((L_LEG + 1.5 * RP) ** 2 - (RB + 0.5 * RP) ** 2)
PRS_END = -0.15
PRS_STEPS = 20
T_FOLD = SIGMA_FOLD / PRS_END


def test_hand_fold_value():
    assert SIGMA_FOLD == pytest.approx(0.2 - 0.05 * math.sqrt(34), abs=1e-15)
    assert 0.0 < T_FOLD < 1.0


@pytest.fixture(scope="module")
def prs_fold():
    mech = us.load("3prs")
    path = us.linear_path("actuators", [0, 0, 0], [PRS_END, 0, 0], PRS_STEPS)
    return mech, us.sweep(mech, path)


def test_actuator_space_fold_is_a_located_dks(prs_fold):
    mech, res = prs_fold
    dks = [e for e in res.events if e.kind == "DKS"]
    assert len(dks) == 1
    e = dks[0]
    assert e.boundary == "leaves"
    assert abs(e.t - T_FOLD) < 1e-8
    assert "leaves the reachable set" in e.text
    assert e.index < 1e-9
    # With the actuators locked the platform turns about A2A3: the line along y through G.
    assert len(e.motions) == 1
    m = e.motions[0]
    s = m.vector[:3] / np.linalg.norm(m.vector[:3])
    assert abs(abs(s @ Y) - 1.0) < 1e-6
    foot = np.cross(m.vector[:3], m.vector[3:]) / (m.vector[:3] @ m.vector[:3])
    assert dist_to_line([-RP / 2, 0, H], Y, foot) < 1e-6


def test_samples_past_the_fold_are_one_failed_run(prs_fold):
    _, res = prs_fold
    past = [float(t) for t in res.t if t > T_FOLD]
    assert [t for t, _ in res.failed] == pytest.approx(past)
    assert len(res.failed_runs) == 1
    run = res.failed_runs[0]
    assert run.count == len(past)
    assert run.first == pytest.approx(past[0]) and run.last == pytest.approx(past[-1])
    assert "leaves the reachable set" in run.cause and "DKS" in run.cause
    assert res.complete is False


def test_cli_fold_exit_1_with_one_line_summary(capsys, tmp_path):
    out_csv = tmp_path / "s.csv"
    args = ["sweep", "3prs", "--from-actuators", "0", "0", "0",
            "--to-actuators", repr(PRS_END), "0", "0", "--steps", str(PRS_STEPS),
            "--csv", str(out_csv)]
    assert main(args) == 1
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert sum(1 for ln in lines if ln.lstrip().startswith("failed:")) == 1
    assert "no singularity found" not in text
    assert any(ln.lstrip().startswith("DKS at t = ") for ln in lines)
    assert out_csv.read_text().count("\n") == PRS_STEPS + 2  # header + every sample
    assert main([*args, "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["complete"] is False and len(d["failed_runs"]) == 1
    assert [e["kind"] for e in d["events"]] == ["DKS"]


def test_path_where_every_sample_fails_is_no_clean_report(capsys):
    # The 3-RRR platform 5 m away: no leg reaches (l1 + l2 is a fraction of a metre).
    args = ["sweep", "3rrr", "--from-pose", "5", "0", "0", "0", "0", "0",
            "--to-pose", "6", "0", "0", "0", "0", "0", "--steps", "4"]
    assert main(args) == 1
    text = capsys.readouterr().out
    assert "no singularity found" not in text
    assert "generic platform constraint order" not in text
    assert "order -1" not in text
    assert "no sample could be assembled" in text
    assert main([*args, "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["generic_constraint_order"] is None
    assert d["events"] == [] and d["failed_runs"][0]["count"] == 5


def test_complete_sweep_exits_0(capsys):
    assert main(["sweep", "3prs", "--from-actuators", "0", "0", "0",
                 "--to-actuators", "0.02", "0.01", "0", "--steps", "4"]) == 0
    assert "no singularity found along the path" in capsys.readouterr().out


# --------------------------------------------------------------------------------------------
# 3-PRRR (models/3prrr, l1 0.15, l2 0.3): platform pose (0, t, 0). In limb 1's plane A1 =
# (−l2, −l1) and C1 = (t, 0); the limb is stretched when (t + l2)² + l1² = (l1 + l2)², i.e.
# t* = √(l2² + 2 l1 l2) − l2 = (√2 − 1) l2: the limb motion order drops 4 → 3 (IKS), and the
# platform cannot go farther.
# --------------------------------------------------------------------------------------------
L1, L2 = 0.15, 0.3
Y_STRETCH = math.sqrt(L2**2 + 2 * L1 * L2) - L2


def test_limb_stretched_on_a_pose_path_is_an_iks_with_an_index():
    mech = us.load("3prrr")
    y_end = 0.2
    res = us.sweep(mech, us.linear_path("pose", [0] * 6, [0, y_end, 0, 0, 0, 0], 10))
    t_star = Y_STRETCH / y_end
    iks = [e for e in res.events if e.kind == "IKS"]
    assert len(iks) == 1
    assert abs(iks[0].t - t_star) < 1e-8
    assert iks[0].index < 1e-9
    assert "limb 1 loses 1 motion" in iks[0].text
    # The inverse index goes continuously to 0 on the way (no actuator loses transmission).
    idx = res.series["index_inverse"]
    good = ~np.isnan(idx)
    before = idx[good & (res.t < t_star)]
    assert np.all(np.diff(before[-4:]) < 0)
    assert before[-1] < 0.5 * before[0]


def test_flag_at_a_sample_always_has_its_index_below_tol():
    # A sample exactly at the stretched limb (assembled from the closed-form joint values of
    # models/3prrr/README.md is hard; the sweep sample nearest is enough): wherever a flag is
    # on in the series its index is below the rank tolerance.
    mech = us.load("3prrr")
    res = us.sweep(mech, us.linear_path("pose", [0] * 6, [0, Y_STRETCH, 0, 0, 0, 0], 5))
    for key in ("inverse", "direct", "constraint"):
        flag, idx = res.series[key], res.series[f"index_{key}"]
        on = flag == 1.0
        assert np.all(idx[on] < res.tol), key


# --------------------------------------------------------------------------------------------
# UR5 on a q path: the elbow singularity at q_elbow = 0 (upper arm and forearm collinear) and
# the wrist singularity at q_wrist2 = 0 (wrist_1 and wrist_3 axes parallel). The same verdict
# with and without actuators.
# --------------------------------------------------------------------------------------------
needs_erd = pytest.mark.skipif(example_robot_data_robots() is None,
                               reason="example-robot-data is not installed")


@needs_erd
@pytest.mark.parametrize("with_actuators", [False, True])
def test_serial_robot_sweep_finds_elbow_and_wrist_with_or_without_actuators(with_actuators):
    mech = us.load("ur5")
    q0 = np.array([0.1, -0.9, -0.3, -0.4, -0.15, 0.3])
    q1 = np.array([0.1, -0.9, 0.2, -0.4, 0.35, 0.3])
    # elbow crosses 0 at t = 0.3 / 0.5 = 0.6; wrist_2 at t = 0.15 / 0.5 = 0.3.
    acts = list(mech.joint_names) if with_actuators else []
    res = us.sweep(mech, us.linear_path("q", q0, q1, 10), actuators=acts)
    iks = sorted(e.t for e in res.events if e.kind == "IKS")
    assert iks == pytest.approx([0.3, 0.6], abs=1e-8)
    for e in res.events:
        a = us.analyse(mech, us.Configuration(e.q, 0.0), actuators=acts, finite=False)
        assert "loses" in a.singularity.text
    assert res.complete


# --------------------------------------------------------------------------------------------
# Agile Eye (models/agileeye): actuators (0, 0, φ) turn the platform about z by φ; at φ = π/2
# v1 = −u1: limb 1 loses a motion (IKS) and with the actuators locked the platform turns
# about x (DKS): a combined singularity, each event printed once with its own finding.
# --------------------------------------------------------------------------------------------
def test_combined_singularity_gives_one_event_per_kind_with_its_own_text(capsys):
    lo, hi = math.pi / 2 - 0.3, math.pi / 2 + 0.2
    mech = us.load("agileeye")
    res = us.sweep(mech, us.linear_path("actuators", [0, 0, lo], [0, 0, hi], 10))
    t_star = 0.3 / 0.5
    kinds = sorted(e.kind for e in res.events)
    assert kinds == ["DKS", "IKS"]
    for e in res.events:
        assert abs(e.t - t_star) < 1e-7
        assert "no singularity" not in e.text
    by = {e.kind: e for e in res.events}
    assert by["IKS"].text.startswith("inverse kinematic singularity")
    assert "direct kinematic" not in by["IKS"].text
    assert by["DKS"].text.startswith("direct kinematic singularity")
    assert "inverse kinematic" not in by["DKS"].text
    # The uncontrolled motion: the rotation about x through the centre O.
    (m,) = by["DKS"].motions
    s = m.vector[:3] / np.linalg.norm(m.vector[:3])
    assert abs(abs(s[0]) - 1.0) < 1e-6
    assert np.linalg.norm(m.vector[3:]) < 1e-6 * np.linalg.norm(m.vector[:3])
    assert main(["sweep", "agileeye", "--from-actuators", "0", "0", repr(lo),
                 "--to-actuators", "0", "0", repr(hi), "--steps", "10"]) == 0
    out = capsys.readouterr().out
    assert out.count("IKS at t =") == 1 and out.count("DKS at t =") == 1


def test_refined_events_are_described_at_the_singular_point():
    # Every event, re-analysed at its configuration with its description tolerance, has its
    # own flag on (the text of a refined event never says "no singularity").
    mech = us.load("agileeye")
    lo, hi = math.pi / 2 - 0.31, math.pi / 2 + 0.17
    res = us.sweep(mech, us.linear_path("actuators", [0, 0, lo], [0, 0, hi], 7))
    assert res.events
    key = {"IKS": "inverse", "DKS": "direct", "CS": "constraint"}
    for e in res.events:
        a = us.analyse(mech, us.Configuration(e.q, 0.0), tol=e.describe_tol, finite=False)
        assert getattr(a.singularity, key[e.kind]) is True
        assert e.t == pytest.approx((math.pi / 2 - lo) / (hi - lo), abs=1e-7)


def test_dks_coinciding_with_a_cs_is_reported_by_a_sweep():
    # The 3-UPU spherical wrist of tests/test_singularities.py at its drawn configuration: every
    # leg line meets the vertical through O (DKS: with the legs locked the platform turns about
    # it) and the constraint forces are horizontal (CS: the vertical translation is gained).
    # Turning about the vertical (yaw) leaves both; the path crosses yaw = 0 at t* = 0.2 / 0.45.
    from parallel_geometry import WRIST, wrist_urdf

    mech = us.Mechanism.from_urdf_string(wrist_urdf())
    h = WRIST["h0"]
    res = us.sweep(mech, us.linear_path("pose", [0, 0, h, 0, 0, -0.2], [0, 0, h, 0, 0, 0.25], 9))
    t_star = 0.2 / 0.45
    by = {e.kind: e for e in res.events}
    assert sorted(by) == ["CS", "DKS"]
    assert abs(by["CS"].t - t_star) < 1e-8 and abs(by["DKS"].t - t_star) < 1e-8
    (gained,) = by["CS"].motions  # the translation along z
    assert np.allclose(gained.vector[:3], 0, atol=1e-9)
    assert abs(abs(gained.vector[5]) - 1.0) < 1e-6
    (turn,) = by["DKS"].motions  # the rotation about the vertical through O = (0, 0, h)
    s = turn.vector[:3] / np.linalg.norm(turn.vector[:3])
    assert abs(abs(s[2]) - 1.0) < 1e-6
    foot = np.cross(turn.vector[:3], turn.vector[3:]) / (turn.vector[:3] @ turn.vector[:3])
    assert np.linalg.norm(foot[:2]) < 1e-6


@pytest.mark.parametrize("steps", [7, 20, 33])
def test_fold_is_found_whatever_the_sampling(steps):
    # models/fivebar/README.md: actuators (R1_base, R2_base) = (0, s) reach the fold where the
    # distal links are aligned, |B1 B2| = 2 l2, at s* = -0.6096386601 (closed form there).
    # The bisection stops a hair off the fold, where the held values are not on it: the fold
    # system takes the path parameter as an unknown, so the event is found for any sampling.
    s_star, s_end = -0.6096386601, -0.8
    mech = us.load("fivebar")
    res = us.sweep(mech, us.linear_path("actuators", [0, 0], [0, s_end], steps))
    dks = [e for e in res.events if e.kind == "DKS"]
    assert len(dks) == 1 and dks[0].boundary == "leaves"
    assert abs(dks[0].t - s_star / s_end) < 1e-9
    assert "leaves the reachable set" in res.failed_runs[0].cause


def test_crossing_between_samples_found_when_no_sample_is_near_zero():
    # The 3-RPR of seed Example 8 (tests/parallel_geometry.py): at x = y = 0 the DKS is at the
    # orientation φ* where the three leg lines meet. From φ* − 0.3 to φ* + 0.5 in 4 steps the
    # crossing (t* = 0.3 / 0.8 = 0.375) lies between samples 0.25 and 0.5, where the direct
    # index reads about 0.07 on both sides, above any fixed "near zero" threshold; the index
    # falls linearly, so the V through the samples reaches 0 between them.
    from parallel_geometry import rpr_concurrent_phi

    phs = rpr_concurrent_phi()
    mech = us.load("3rpr")
    res = us.sweep(mech, us.linear_path("pose", [0, 0, 0, 0, 0, phs - 0.3],
                                        [0, 0, 0, 0, 0, phs + 0.5], 4))
    assert np.nanmin(res.series["index_direct"]) > 0.05
    dks = [e for e in res.events if e.kind == "DKS"]
    assert len(dks) == 1 and abs(dks[0].t - 0.375) < 1e-8


def sarrus_urdf() -> str:
    """A Sarrus linkage: 1 DOF (translation along z) where Grübler–Kutzbach gives 0.

    Limb 1: three revolutes along x, links 0.2 and 0.2 in the y-z plane, from B1 = 0 to the
    platform point P = (0, 0, z), z = 0.4 sin β (β the first link's elevation; β0 = 0.5 at
    q = 0, so q(R11) = β − 0.5). Limb 2: three revolutes along y, links 0.3 and 0.3 in the x-z
    plane, from (0.5, 0, −0.1) to (0.5, 0, z). R11 is actuated. At β = 0 (q = −0.5) limb 1 is
    folded flat, R13 on R11's axis: R11 has no elimination screw (IKS) and, with R11 locked,
    the platform still translates along z (DKS).
    """
    b0 = 0.5
    y1, z1 = 0.2 * math.cos(b0), 0.2 * math.sin(b0)
    z = 2 * z1
    h2 = (z + 0.1) / 2
    x2 = math.sqrt(0.3**2 - h2**2)
    inertial = ('<inertial><mass value="0.001"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6"'
                ' ixy="0" ixz="0" iyz="0"/></inertial>')
    links = "".join(f'<link name="{n}">{inertial}</link>'
                    for n in ("base", "L11", "L12", "tip1", "platform", "L21", "L22"))

    def rev(name, parent, child, xyz, axis):
        return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
                f'<child link="{child}"/><origin xyz="{xyz}"/><axis xyz="{axis}"/>'
                '<limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>')

    return ('<robot name="sarrus"><mechanism base="base" platform="platform"/>' + links
            + rev("R11", "base", "L11", "0 0 0", "1 0 0")
            + rev("R12", "L11", "L12", f"0 {y1!r} {z1!r}", "1 0 0")
            + rev("R13", "L12", "tip1", f"0 {-y1!r} {z1!r}", "1 0 0")
            + '<joint name="platform_mount" type="fixed"><parent link="tip1"/>'
              '<child link="platform"/></joint>'
            + rev("R21", "base", "L21", "0.5 0 -0.1", "0 1 0")
            + rev("R22", "L21", "L22", f"{x2!r} 0 {h2!r}", "0 1 0")
            + '<loop_joint name="R23" type="revolute">'
              f'<link1 link="L22" xyz="{-x2!r} 0 {h2!r}"/><link2 link="platform" xyz="0.5 0 0"/>'
              '<axis xyz="0 1 0"/></loop_joint><actuator joint="R11"/></robot>')


def test_dks_where_an_elimination_screw_does_not_exist_has_index_0():
    mech = us.Mechanism.from_urdf_string(sarrus_urdf())
    a = us.analyse(mech, finite=False)
    assert a.mobility.dof == 1 and a.mobility.translations == 1
    assert a.mobility.grubler_kutzbach == 0
    s = us.analyse(mech, mech.assemble(actuators=[-0.5]), finite=False).singularity
    assert s.inverse and s.direct
    assert s.indices["direct"] < 1e-9 and s.indices["inverse"] < 1e-9
    (m,) = s.uncontrolled  # the translation along z
    assert np.allclose(m.vector[:3], 0, atol=1e-9) and abs(abs(m.vector[5]) - 1) < 1e-6


@pytest.mark.parametrize(("model", "acts"), [
    # Agile Eye at actuators (0, 0, π/2): limb 1 loses a motion (v1 = −u1, so R1_base has no
    # elimination screw) and, locked, the platform turns about x: IKS and DKS together.
    ("agileeye", [0.0, 0.0, math.pi / 2]),
    # 3-PRS at its actuator fold σ* (above): DKS.
    ("3prs", [SIGMA_FOLD, 0.0, 0.0]),
])
def test_every_flag_on_has_its_index_below_tol(model, acts):
    mech = us.load(model)
    s = us.analyse(mech, mech.assemble(actuators=acts), finite=False).singularity
    flagged = [k for k in ("inverse", "direct", "constraint") if getattr(s, k)]
    assert flagged
    for k in flagged:
        assert s.indices[k] < 1e-9, (k, s.indices)


def test_entry_into_the_reachable_set_is_located():
    # The five-bar fold of the test above, swept the other way: from s = -0.8 (unreachable)
    # to 0; the path enters the reachable set at the fold, t* = (s* - s0) / (0 - s0).
    s_star, s0 = -0.6096386601, -0.8
    mech = us.load("fivebar")
    res = us.sweep(mech, us.linear_path("actuators", [0, s0], [0, 0], 20))
    t_star = (s_star - s0) / (0 - s0)
    (dks,) = [e for e in res.events if e.kind == "DKS"]
    assert dks.boundary == "enters" and abs(dks.t - t_star) < 1e-9
    assert "enters the reachable set" in dks.text
    (run,) = res.failed_runs
    assert run.first == 0.0 and run.last < t_star
    assert "enters the reachable set at t = " in run.cause


def test_sweep_starting_on_a_degenerate_branch_says_so():
    # Sarrus (above): from the drawn configuration (β = 0.5), holding R11 at q = -0.8 (β = -0.3)
    # the assembly folds limb 1 back onto its base point (z = 0 for every β): on that branch
    # the platform cannot move at all (limb 1 and limb 2 constraints span all six wrenches).
    mech = us.Mechanism.from_urdf_string(sarrus_urdf())
    res = us.sweep(mech, us.linear_path("actuators", [-0.8], [-0.1], 10))
    assert res.generic_constraint_order == 6
    assert any("degenerate assembly branch" in n for n in res.notes)
    # Started from the drawn configuration's own branch (β0 = 0.5 → 0.7, platform z > 0) the
    # sweep is regular: no note.
    res = us.sweep(mech, us.linear_path("actuators", [0.0], [0.2], 4),
                   start=mech.reference_q())
    assert res.notes == () and res.generic_constraint_order == 5


def test_cli_start_q_is_the_first_guess(capsys):
    mech = us.load("3rps")
    q0 = " ".join(repr(float(v)) for v in mech.reference_q())
    args = ["sweep", "3rps", "--from-actuators", "0", "0", "0", "--to-actuators", "0.01",
            "0.01", "0.01", "--steps", "2", "--json"]
    assert main(args) == 0
    a = json.loads(capsys.readouterr().out)
    assert main([*args, "--start-q", *q0.split()]) == 0
    b = json.loads(capsys.readouterr().out)
    assert a["series"] == b["series"]
    assert main([*args[:-1], "--start-q", "1", "2"]) == 2
    assert "q has 2 values" in capsys.readouterr().err


def test_candidate_prefilter_keeps_every_dip_and_flag_onset():
    # The scan decides only at the prefilter's samples; every sample where dips holds or a
    # flag region starts (the per-sample rules) must be among them. Random series with
    # plateaus (values from a small set), NaN and failed samples.
    from urdfscrew.sweeps.events import candidate_samples, dips

    rng = np.random.default_rng(7)
    for _ in range(200):
        n = int(rng.integers(1, 30))
        idx = rng.choice([0.0, 1e-12, 0.3, 0.5, 0.5, 1.0, np.nan], size=n)
        flag = rng.choice([0.0, 1.0], size=n)
        ok = rng.random(n) > 0.2
        cand = set(candidate_samples(idx, flag, ok).tolist())
        for i in range(n):
            if not ok[i]:
                continue
            on = ok[i] and flag[i] == 1.0
            starts = on and (i == 0 or not (ok[i - 1] and flag[i - 1] == 1.0))
            if starts or dips(idx, list(ok), i, 1e-6):
                assert i in cand, (idx, flag, ok, i)


def test_every_flag_region_is_reported_once_at_its_onset():
    # Agile Eye, R2 = -R3 from 0 to 1.6 rad (20 000 steps): past the combined DKS/IKS at
    # R2 = π/2 (t = π/3.2) the samples follow a branch where limb 3 is folded (its axes
    # coplanar: an IKS) for a stretch, and the direct index dips many times inside it. Rules
    # (module docstring): a flag region is reported at its onset, even where re-assembling
    # between the samples does not show it (then a note says so), and not again at each dip of
    # another index within it.
    from urdfscrew.sweeps.events import KINDS

    mech = us.load("agileeye")
    t = np.linspace(0.0, 1.0, 20001)
    path = us.Path("actuators", t, np.outer(t, [0.0, 1.6, -1.6]), tuple(mech.actuators))
    res = us.sweep(mech, path)
    assert any(abs(e.t - np.pi / 3.2) < 1e-5 and e.kind == "DKS" for e in res.events)
    for key, kind in KINDS.items():
        flag = res.series[key] == 1.0
        evs = [e.t for e in res.events if e.kind == kind]
        for i in np.flatnonzero(flag & ~np.concatenate([[False], flag[:-1]])):
            assert any(t[max(i - 1, 0)] - 1e-9 <= x <= t[i] + 1e-9 for x in evs), (kind, t[i])
        for x in evs:  # none strictly inside a region (flagged samples on both sides)
            j = int(np.searchsorted(t, x))
            inside = all(flag[k] for k in (j - 2, j - 1, j, j + 1) if 0 <= k < t.size)
            assert not inside, (kind, x)
