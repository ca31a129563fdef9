"""The Python module against the command-line tool's own outputs on the same seeds (the same
numbers, not just "runs"), its input checks, and the GIL released in long calls."""
import json
import os
import threading

import numpy as np
import pytest

import latentwalk as lw
from conftest import CLI, EPISODES, OUT, read_csv, run_cli


# --- Robot -------------------------------------------------------------------------------------

def test_robot_slots(robot):
    assert robot.name == "anymal_c"
    assert robot.leg_names == ["LF", "RF", "LH", "RH"]
    assert robot.joint_names[:3] == ["LF_HAA", "LF_HFE", "LF_KFE"] and len(robot.joint_names) == 12
    assert len(robot.feature_names) == 51
    assert 40 < robot.mass_kg < 60
    assert "anymal_c" in lw.robots() and "go1" in lw.robots()


def test_feet_and_com_match_the_dataset(robot, data):
    """The generator stored FK feet and the CoM of every snapshot: the module's FK gives them again."""
    x = data.x
    for i in range(0, len(data), 397):
        q = x[i, :12]
        feet = robot.feet_in_base(q)
        assert feet.shape == (3, 4)
        np.testing.assert_allclose(feet.T.reshape(-1), x[i, 12:24], atol=1e-12)
        np.testing.assert_allclose(robot.com_in_base(q), data.com[i], atol=1e-12)


def test_foot_jacobian_is_the_derivative_of_the_feet(robot, data):
    q = data.x[7, :12].copy()
    for leg in range(4):
        jac = robot.foot_jacobian(q, leg)
        assert jac.shape == (3, 3)
        numeric = np.zeros((3, 3))
        for k in range(3):
            dq = np.zeros(12)
            dq[3 * leg + k] = 1e-6
            numeric[:, k] = (robot.feet_in_base(q + dq)[:, leg] - robot.feet_in_base(q - dq)[:, leg]) / 2e-6
        np.testing.assert_allclose(jac, numeric, atol=1e-7)
    np.testing.assert_array_equal(robot.foot_jacobian(q, "RH"), robot.foot_jacobian(q, 3))


def test_other_robots_load():
    go1 = lw.Robot("go1")
    assert go1.name == "go1" and go1.urdf_joint_names[0] == "FL_hip_joint"
    np.testing.assert_array_equal(go1.foot_jacobian(np.zeros(12), "FL"), go1.foot_jacobian(np.zeros(12), "LF"))


# --- Stability LP and dataset -------------------------------------------------------------------

def test_generate_gives_the_cli_dataset(robot, data):
    """ctest's fixture ran `latentwalk generate --samples 4000 --seed 1`; the module, the same bytes."""
    mine = lw.generate(robot, samples=4000, seed=1, threads=1)
    assert len(mine) == len(data) == 4000 and mine.seed == 1
    np.testing.assert_array_equal(mine.table, data.table)


def test_dataset_arrays(data):
    assert data.x.shape == (4000, 51) and data.x.dtype == np.float64
    assert not data.x.flags.owndata  # a view of the table, not a copy
    assert set(np.unique(data.stance)) == set(range(8))
    assert set(np.unique(data.split)) == {0, 1}
    assert 0.7 < data.stable.mean() < 0.9
    for s in range(8):
        np.testing.assert_array_equal(data.contact[data.stance == s], np.tile(lw.Robot.stance_contacts(s), (np.sum(data.stance == s), 1)))


def test_is_stable_matches_the_dataset_labels(robot, data):
    x, stable, contact = data.x, data.stable, data.contact
    given = lw.is_stable(robot, x, contact)
    assert given.dtype == bool and given.shape == (4000,)
    # The generator's gravity is m g R^T z exactly; x's g is rounded once more: borderline
    # poses may flip. At most 0.1 % may differ.
    assert np.mean(given != stable) <= 1e-3
    inferred = lw.is_stable(robot, x)  # contacts where x has forces
    np.testing.assert_array_equal(inferred, given)
    assert lw.is_stable(robot, x[0], contact[0]) == given[0]


# --- Model, activation maximisation, Table I ----------------------------------------------------

def test_episode_rows_and_latent_am_match_evaluate(robot, model, data, evaluation):
    rows = lw.episode_rows(data, episodes=EPISODES, seed=1)
    assert [int(e["dataset_row"]) for e in evaluation["episodes"] if e["method"] == "latent_am"] == rows
    result = model.am(data.x[rows], space="latent", threads=2)
    assert result["x"].shape == (EPISODES, 301, 51)
    for e in range(3):
        csv = read_csv(os.path.join(evaluation["out"], "trajectories", f"latent_am_{e:03d}.csv"))
        mine = result["x"][e]
        for k, name in enumerate(robot.feature_names):
            np.testing.assert_allclose(mine[:, k], csv[name], rtol=1e-8, atol=1e-8, err_msg=name)
        np.testing.assert_allclose(result["p_stable"][e], csv["p_stable"], rtol=1e-8, atol=1e-9)
    np.testing.assert_array_equal(result["x"][:, 0], data.x[rows])


def test_table_one_row_matches_results_json(robot, model, data, evaluation):
    """Latent-AM's and input-AM's success by margin, judged by the module, are evaluate's."""
    rows = lw.episode_rows(data, episodes=EPISODES, seed=1)
    for method, space in [("latent_am", "latent"), ("input_am", "input")]:
        result = model.am(data.x[rows], space=space, threads=2)
        judged = lw.judge_episodes(robot, result["x"], data.contact[rows], result["stance_probability"][:, -1])
        expected = evaluation["results"][method]["success_by_margin"]
        for k, margin in enumerate(["0", "7", "13", "19", "25", "31"]):
            assert judged["success_by_margin"][:, k].sum() == round(expected[margin]["p"] * expected[margin]["n"]), (method, margin)


def test_am_never_holds_below_zero_and_takes_no_steps(model, data):
    """stop <= 0 never holds (as 0 does), and steps=0 returns the start alone."""
    x0 = data.x[lw.episode_rows(data, episodes=4, seed=1)]
    never = model.am(x0, steps=20, stop=0.0, threads=1)
    below = model.am(x0, steps=20, stop=-1.0, threads=1)
    np.testing.assert_array_equal(never["x"], below["x"])
    start = model.am(x0, steps=0, threads=1)
    assert start["x"].shape == (4, 1, 51)
    np.testing.assert_array_equal(start["x"][:, 0], x0)


def test_predictors_and_codes(model, data, evaluation):
    x0 = data.x[lw.episode_rows(data, episodes=EPISODES, seed=1)]
    z = model.encode(x0)
    assert z.shape == (EPISODES, 64) and model.latent_dim == 64
    result = model.am(x0, threads=2)
    np.testing.assert_allclose(z, result["z0"], rtol=1e-6, atol=1e-6)
    # Tick 0's p_stable of evaluate is the latent predictor at the encoder mean. Model.p_stable is
    # the tool's batch predictor (the standardisation folded into the first layer, two threads):
    # the same function up to float rounding, 7e-6 at most over 1,000 states of out/dataset.lwds.
    np.testing.assert_allclose(model.p_stable(x0), result["p_stable"][:, 0], rtol=0, atol=2e-5)
    np.testing.assert_allclose(model.latent_p_stable(z), result["p_stable"][:, 0], rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(model.latent_p_stable(z), model.p_stable(x0), rtol=0, atol=2e-5)
    # After the offset ramp the command is the decoded code itself.
    np.testing.assert_allclose(model.decode(result["z_final"]), result["x"][:, -1], rtol=1e-4, atol=1e-4)
    s = model.stance_probabilities(x0)
    assert s.shape == (EPISODES, 4) and np.all((s >= 0) & (s <= 1))
    # The stance predictor knows the training stances: bits right for most stable training rows.
    train = (data.split == 0) & data.stable
    bits = model.stance_probabilities(data.x[train]) > 0.5
    first_bit = data.columns.index("s0")
    truth = data.table[train][:, first_bit:first_bit + 4] > 0.5
    assert np.mean(np.all(bits == truth, axis=1)) > 0.9
    assert isinstance(model.p_stable(x0[0]), float)


def test_a_model_for_another_robot_is_refused():
    with pytest.raises(ValueError, match="trained for robot 'go1'"):
        lw.Model(lw.Model(robot=lw.Robot("go1")).path, robot=lw.Robot())


# --- Walk and physics ---------------------------------------------------------------------------

def test_plan_walk_is_the_cli_walk(robot, plan, walk_dir):
    csv = read_csv(os.path.join(walk_dir, "trajectory.csv"))
    assert plan["x"].shape == (1200, 51)
    for k, name in enumerate(robot.feature_names):
        np.testing.assert_allclose(plan["x"][:, k], csv[name], rtol=1e-8, atol=1e-8, err_msg=name)
    np.testing.assert_allclose(plan["p_stable"], csv["p_stable"], rtol=1e-8, atol=1e-9)
    np.testing.assert_array_equal(plan["contact"][:, 0], csv["contact_LF"].astype(bool))
    with open(os.path.join(walk_dir, "metrics.json")) as f:
        metrics = json.load(f)
    for key, value in metrics.items():
        if key != "plan_seconds":
            assert plan[key] == value, key
    assert plan["stances_in_order"] and plan["stances_visited"][:8] == list(range(8))


@pytest.mark.parametrize("engine", ["bullet", "mujoco"])
def test_simulate_is_the_cli_simulate(robot, plan, walk_dir, engine):
    out = os.path.join(OUT, "simulate-" + engine)
    run_cli("simulate", "--trajectory", os.path.join(walk_dir, "trajectory.csv"), "--engine", engine, "--out", out)
    with open(os.path.join(out, "sim.json")) as f:
        expected = json.load(f)
    sim = lw.simulate(robot, plan["x"], engine=engine)
    for key, value in expected.items():
        if key not in ("real_time_factor", "trajectory"):
            assert sim[key] == value, key
    csv = read_csv(os.path.join(out, "sim.csv"))
    assert set(csv) == set(sim["columns"])
    for name, column in csv.items():
        np.testing.assert_allclose(sim["columns"][name], column, rtol=1e-8, atol=1e-9, err_msg=name)
    np.testing.assert_array_equal(sim["slip_LF"], sim["columns"]["slip_LF"])
    assert not sim["fell"] and sim["slip_max_m"] < 0.015


def test_simulate_takes_a_robots_own_stance_tracker_defaults():
    """A robot config's tracking.stance_settings are simulate's defaults for that robot (Go1 follows
    its standing feet, feet_following 0.5, where the table has 0), and a keyword given wins."""
    go1 = lw.Robot("go1")
    plan = lw.Model(robot=go1).plan_walk(windows=1, iterations=5)
    assert lw.stance_tracking_settings()["feet_following"][0] == 0.0
    default = lw.simulate(go1, plan["x"], settle=0.1, end_hold=0.1)
    off = lw.simulate(go1, plan["x"], settle=0.1, end_hold=0.1, feet_following=0.0)
    assert default["stance_tracking"]["feet_following"] == 0.5
    assert off["stance_tracking"]["feet_following"] == 0.0
    assert not np.array_equal(default["columns"]["base_x"], off["columns"]["base_x"])


def test_simulate_takes_the_stance_trackers_settings(robot, plan):
    """The stance tracker's settings are simulate's keywords, named as the CLI's flags, recorded
    in the result's stance_tracking and checked against their ranges."""
    settings = lw.stance_tracking_settings()
    assert settings["base_kp"][0] > 0 and "1/s^2" in settings["base_kp"][3]
    assert settings["least_load_counts_pd"][0] is True
    default = lw.simulate(robot, plan["x"])
    assert default["stance_tracking"]["foot_placement_gain"] == settings["foot_placement"][0]
    tuned = lw.simulate(robot, plan["x"], min_normal_load=0.1, foot_placement=0.0, load_ramp=30)
    assert tuned["stance_tracking"]["min_normal_load"] == 0.1
    assert tuned["stance_tracking"]["foot_placement_gain"] == 0.0
    assert tuned["stance_tracking"]["load_ramp_ticks"] == 30
    assert not np.array_equal(tuned["columns"]["force_LF"], default["columns"]["force_LF"])
    with pytest.raises(ValueError, match="unknown keyword 'base_kpp'"):
        lw.simulate(robot, plan["x"], base_kpp=1.0)
    with pytest.raises(ValueError, match="min_normal_load: expected 0.0..0.25"):
        lw.simulate(robot, plan["x"], min_normal_load=0.5)
    with pytest.raises(ValueError, match="load_ramp: expected a whole number"):
        lw.simulate(robot, plan["x"], load_ramp=2.5)
    # numpy's scalars are numbers and switches too.
    numpy_tuned = lw.simulate(robot, plan["x"], min_normal_load=np.float64(0.1), foot_placement=np.float32(0.0),
                              load_ramp=np.int64(30), least_load_counts_pd=np.bool_(True))
    assert numpy_tuned["stance_tracking"]["load_ramp_ticks"] == 30
    np.testing.assert_array_equal(numpy_tuned["columns"]["force_LF"], tuned["columns"]["force_LF"])
    with pytest.raises(ValueError, match="min_normal_load: expected a number"):
        lw.simulate(robot, plan["x"], min_normal_load="0.1")


def test_simulate_measures_the_end_pose_at_rest(robot, plan):
    """The walk is still moving at its last tick: held there 0.5 s (the default) the robot comes to
    rest nearer the plan's end; end_hold=0 measures at the last tick."""
    rest = lw.simulate(robot, plan["x"])
    last = lw.simulate(robot, plan["x"], end_hold=0.0)
    assert rest["end_hold_seconds"] == 0.5 and last["end_hold_seconds"] == 0.0
    assert last["distance_m"] == last["distance_at_last_tick_m"]
    assert rest["distance_at_last_tick_m"] == pytest.approx(last["distance_m"], abs=1e-12)
    assert abs(rest["distance_m"] - rest["plan_distance_m"]) < abs(last["distance_m"] - last["plan_distance_m"])
    np.testing.assert_array_equal(rest["columns"]["base_x"], last["columns"]["base_x"])  # the ticks are the same
    with pytest.raises(ValueError, match="end_hold: expected 0..60 s"):
        lw.simulate(robot, plan["x"], end_hold=-1.0)


def test_push_takes_the_controllers_settings_as_keywords(model):
    """The closed-loop controllers' settings are push_trials' keywords, named as `latentwalk push`'s
    flags and checked against the table's ranges before any trial runs."""
    settings = lw.push_controller_settings()
    assert settings["am_steps"][0] == 1 and settings["stop"][0] == pytest.approx(0.999)
    assert type(settings["am_steps"][0]) is int and type(settings["stop"][0]) is float
    assert settings["steps"][0] is True and "swing" in settings["steps"][3]
    trials = lw.push_sweep(starts=1, directions=1, impulses=[0.5], methods=["hold"], engines=["bullet"])
    with pytest.raises(ValueError, match="am_steps: expected 1.0..1000.0"):
        lw.push_trials(model, trials, am_steps=0)
    with pytest.raises(ValueError, match="unknown keyword 'am_stepz'"):
        lw.push_trials(model, trials, am_stepz=2)
    with pytest.raises(ValueError, match="steps: expected True or False"):
        lw.push_trials(model, trials, steps=1)


# --- Bad input ----------------------------------------------------------------------------------

def test_plan_walk_takes_the_step_and_the_slope(model):
    """The commanded step and slope reach the plan: metrics carry them, and a longer step moves
    the footprint (1 window, few iterations: what is planned, not how well)."""
    short = model.plan_walk(windows=1, iterations=5, step_length=0.10)
    long = model.plan_walk(windows=1, iterations=5, step_length=0.30)
    assert short["commanded_step_length_m"] == pytest.approx(0.10)
    assert long["commanded_step_length_m"] == pytest.approx(0.30)
    assert "ground" not in short
    sloped = model.plan_walk(windows=1, iterations=5, slope=(8.0, -2.0))
    assert sloped["ground"]["pitch_deg"] == pytest.approx(8.0)
    assert sloped["ground"]["roll_deg"] == pytest.approx(-2.0)
    # The start stands on the slope: gravity in the base leans 8 degrees (and 2) from the feet.
    g = sloped["x"][0, 48:51]
    lean = np.degrees(np.arccos(-g[2] / np.linalg.norm(g)))
    assert lean == pytest.approx(np.degrees(np.arccos(np.cos(np.radians(8)) * np.cos(np.radians(2)))), abs=3.0)  # decoded: within a few degrees


def test_plan_walk_warm_starts_a_window_a_gait_cycle_later(model):
    """warm_iterations reaches the planner: from the third window on each takes that many
    iterations (metrics' per-window count), the first two the full count; 0 is every window cold."""
    warm = model.plan_walk(windows=4, iterations=4, warm_iterations=2)
    assert list(warm["iterations"]) == [4, 4, 2, 2]
    cold = model.plan_walk(windows=3, iterations=4)
    assert list(cold["iterations"]) == [4, 4, 4]
    with pytest.raises(ValueError, match="warm_iterations"):
        model.plan_walk(windows=3, iterations=4, warm_iterations=-1)


def test_plan_walk_takes_the_cadence_and_the_step(model):
    """window_ticks sets the windows' length (the cadence) and step the optimiser's first step, as
    `walk --window-ticks --step`: a 120-tick window plans 120 ticks, and another step another plan."""
    short = model.plan_walk(windows=1, iterations=3, window_ticks=120)
    assert len(short["t"]) == 120 and short["ticks"] == 120
    bigger = model.plan_walk(windows=1, iterations=3, window_ticks=120, step=0.06)
    assert not np.array_equal(short["x"], bigger["x"])
    with pytest.raises(ValueError, match="window_ticks"):
        model.plan_walk(windows=1, iterations=3, window_ticks=10)
    with pytest.raises(ValueError, match="step"):
        model.plan_walk(windows=1, iterations=3, step=0.0)


def test_plan_walk_decodes_at_knots_and_picks_the_cadence(model):
    """knot_ticks=N decodes every N-th tick (and a window's last) and interpolates between, as
    `walk --knot-ticks`: the joints between two knots are their linear blend; a goal whose step
    at 2 s windows passes 0.2 m a cycle walks at 1.5 s windows unless window_ticks is given."""
    knots = model.plan_walk(windows=1, iterations=3, window_ticks=120, knot_ticks=4)
    assert knots["knot_ticks"] == 4 and knots["window_ticks"] == 120
    q = knots["x"][100:121, :12]  # past the start's 100-tick ramp
    assert np.allclose(q[1:4], [0.75 * q[0] + 0.25 * q[4], 0.5 * q[0] + 0.5 * q[4], 0.25 * q[0] + 0.75 * q[4]], atol=1e-5)
    every = model.plan_walk(windows=1, iterations=3, window_ticks=120)
    assert "knot_ticks" not in every
    with pytest.raises(ValueError, match="knot_ticks"):
        model.plan_walk(windows=1, iterations=3, window_ticks=120, knot_ticks=31)
    towr = model.plan_walk(iterations=2, goal=(0.6, 0.0, 0.0), duration=6)
    assert towr["window_ticks"] == 300 and towr["windows"] == 4
    kept = model.plan_walk(iterations=2, goal=(0.6, 0.0, 0.0), duration=6, window_ticks=400)
    assert kept["window_ticks"] == 400 and kept["windows"] == 3
    with pytest.raises(ValueError, match="knot_ticks: expected 1..75"):  # a quarter of the 300 ticks the goal picked
        model.plan_walk(iterations=2, goal=(0.6, 0.0, 0.0), duration=6, knot_ticks=76)


def test_plan_walk_takes_a_goal_or_a_velocity(model):
    """A goal sets the windows and the step and is reported beside the pose reached (few
    iterations: what is planned and recorded, not how well)."""
    turn = model.plan_walk(iterations=5, goal=(0.0, 0.0, np.pi / 2))
    assert turn["windows"] == 6  # 90 degrees at 30 per cycle, two windows per cycle
    assert turn["goal"] == {"x_m": 0.0, "y_m": 0.0, "yaw_rad": pytest.approx(np.pi / 2)}
    assert 1 <= turn["plans"] <= 5  # the first and up to four re-aimed plans
    assert turn["step_per_cycle"]["yaw_rad"] != 0
    reached = turn["reached"]
    error = np.hypot(reached["x_m"], reached["y_m"])
    assert turn["goal_error"]["position_m"] == pytest.approx(error)
    assert turn["goal_error"]["yaw_rad"] == pytest.approx(abs(np.pi / 2 - reached["yaw_rad"]))
    # Every plan made, in order; the returned one among them.
    assert len(turn["attempts"]) == turn["plans"]
    assert turn["goal_error"] in [a["goal_error"] for a in turn["attempts"]]
    assert turn["attempts"][0]["step_per_cycle"]["yaw_rad"] == pytest.approx(np.pi / 2 / 3)
    ahead = model.plan_walk(iterations=5, velocity=(0.05, 0.0, 0.0), duration=4.0)
    assert ahead["windows"] == 2 and ahead["duration_s"] == pytest.approx(4.0)
    assert ahead["goal"]["x_m"] == pytest.approx(0.2)  # 0.05 m/s for 4 s
    assert "goal" not in model.plan_walk(windows=1, iterations=5)

def test_command_model_is_made_once_and_kept(robot, tmp_path):
    """A goal or a slope the shipped model does not know gets its own model, made in cache_dir
    (small and short-trained here), then read back; the level straight walk keeps the shipped one."""
    shipped = lw.command_model(robot)
    assert shipped.path == lw.Model(robot=robot).path
    sloped = lw.command_model(robot, slope=10, cache_dir=str(tmp_path), samples=800, epochs=1)
    made = list(tmp_path.iterdir())
    assert [p.name for p in made] == [os.path.basename(sloped.path)]
    assert "pitch10.0" in sloped.path and sloped.robot.name == robot.name
    stamp = made[0].stat().st_mtime_ns
    again = lw.command_model(robot, slope=10, cache_dir=str(tmp_path), samples=800, epochs=1)
    assert again.path == sloped.path and made[0].stat().st_mtime_ns == stamp
    turn = lw.command_model(robot, goal=(0.0, 0.0, np.pi / 2), cache_dir=str(tmp_path), samples=800, epochs=1)
    assert "yaw30.0" in turn.path and len(list(tmp_path.iterdir())) == 2
    walk = turn.plan_walk(iterations=5, goal=(0.0, 0.0, np.pi / 2))
    assert walk["model"] == turn.path
    with pytest.raises(ValueError):
        lw.command_model(robot, slope=45)



@pytest.mark.parametrize("call", [
    lambda r, m: m.plan_walk(goal=(1.0, 2.0)),
    lambda r, m: m.plan_walk(goal="north"),
    lambda r, m: m.plan_walk(goal=(0.1, 0.0, np.nan)),
    lambda r, m: m.plan_walk(velocity=(0.1, 0.0, 0.0)),
    lambda r, m: m.plan_walk(goal=(0.1, 0.0, 0.0), velocity=(0.1, 0.0, 0.0), duration=4.0),
    lambda r, m: m.plan_walk(goal=(0.1, 0.0, 0.0), step_length=0.2),
    lambda r, m: m.plan_walk(goal=(0.1, 0.0, 0.0), duration=0.1),
    lambda r, m: m.plan_walk(goal=(0.1, 0.0, 0.0), duration="long"),
    lambda r, m: m.plan_walk(goal=(0.1, 0.0, 0.0), duration=True),
    lambda r, m: m.plan_walk(goal=(0.1, 0.0, 0.0), windows=2),
    lambda r, m: m.plan_walk(goal=(100.0, 0.0, 0.0)),
    lambda r, m: m.plan_walk(windows=2.5),
    lambda r, m: r.feet_in_base(np.zeros(11)),
    lambda r, m: r.feet_in_base(np.zeros((2, 12))),
    lambda r, m: r.feet_in_base(np.full(12, np.nan)),
    lambda r, m: r.foot_jacobian(np.zeros(12), 4),
    lambda r, m: r.foot_jacobian(np.zeros(12), "XX"),
    lambda r, m: r.com_in_base("abc"),
    lambda r, m: lw.is_stable(r, np.zeros((3, 50))),
    lambda r, m: lw.is_stable(r, np.zeros(51)),
    lambda r, m: lw.is_stable(r, np.ones((2, 51)), np.ones((3, 4))),
    lambda r, m: m.encode(np.zeros((4, 52))),
    lambda r, m: m.encode(np.array([[np.nan] * 51])),
    lambda r, m: m.decode(np.zeros(63)),
    lambda r, m: m.p_stable(np.zeros((0, 3))),
    lambda r, m: m.latent_am(np.zeros(51), steps=-1),
    lambda r, m: m.latent_am(np.full(51, np.inf)),
    lambda r, m: m.latent_am(np.zeros((0, 51))),
    lambda r, m: m.am(np.zeros(51), threads=100000),
    lambda r, m: m.am(np.ones((1000, 51)), steps=1000000),
    lambda r, m: m.latent_am(np.ones(51), stance_goal="two"),
    lambda r, m: lw.generate(r, 100, threads=100000),
    lambda r, m: lw.Model(robot="anymal_c"),
    lambda r, m: m.plan_walk(windows=1, slip_weight="big"),
    lambda r, m: lw.judge_episodes(r, np.zeros((1, 5, 51)), np.ones((1, 4))),
    lambda r, m: lw.simulate(r, np.zeros((5, 51))),
    lambda r, m: m.am(np.zeros(51), space="joint"),
    lambda r, m: m.latent_am(np.zeros(51), stance_goal=9),
    lambda r, m: m.plan_walk(windows=0),
    lambda r, m: m.plan_walk(windows=1, no_such_weight=1.0),
    lambda r, m: m.plan_walk(windows=1, slope=45.0),
    lambda r, m: m.plan_walk(windows=1, slope=(1.0, 2.0, 3.0)),
    lambda r, m: m.plan_walk(windows=1, slope="steep"),
    lambda r, m: m.plan_walk(windows=1, step_length=-0.1),
    lambda r, m: lw.simulate(r, np.zeros((1, 51))),
    lambda r, m: lw.simulate(r, np.zeros((5, 51)), engine="ode"),
    lambda r, m: lw.simulate(r, "/nonexistent/trajectory.csv"),
    lambda r, m: lw.Dataset.load("/nonexistent/dataset.lwds"),
    lambda r, m: lw.Robot("no_such_robot"),
    lambda r, m: lw.Model("/nonexistent/model.lwmodel"),
    lambda r, m: lw.judge_episodes(r, np.zeros((2, 5, 50)), np.ones((2, 4))),
])
def test_bad_input_raises_value_error(robot, model, call):
    with pytest.raises(ValueError):
        call(robot, model)


def test_corrupt_files_raise_value_error(tmp_path, dataset_path):
    broken = tmp_path / "broken.lwds"
    broken.write_bytes(open(dataset_path, "rb").read()[:1000])
    with pytest.raises(ValueError):
        lw.Dataset.load(str(broken))
    not_a_model = tmp_path / "x.lwmodel"
    not_a_model.write_bytes(b"hello")
    with pytest.raises(ValueError):
        lw.Model(str(not_a_model))


# --- The GIL and the documentation --------------------------------------------------------------

def test_long_calls_release_the_gil(model):
    """A Python thread keeps counting while a walk is planned: it could not if the GIL were held."""
    count = [0]
    done = threading.Event()

    def counter():
        while not done.is_set():
            count[0] += 1

    thread = threading.Thread(target=counter)
    thread.start()
    start = count[0]
    model.plan_walk(windows=1, iterations=30)
    during = count[0] - start
    done.set()
    thread.join()
    assert during > 10000


def test_every_function_has_a_docstring():
    assert "latent" in lw.__doc__.lower()
    for name in dir(lw):
        if name.startswith("_"):
            continue
        obj = getattr(lw, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 20, name
        if isinstance(obj, type):
            for member in dir(obj):
                if not member.startswith("_"):
                    assert getattr(obj, member).__doc__, f"{name}.{member}"
