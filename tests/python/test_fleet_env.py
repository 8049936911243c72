"""utmsim.FleetEnv: a corridor fleet with PettingZoo's Parallel API (tools/python/fleet_env.h)."""

import csv
import subprocess

import numpy as np
import pytest

utmsim = pytest.importorskip("utmsim")

CORRIDOR = "scenarios/corridors/corridor_low.pbtxt"


def test_reset_and_step_on_a_stock_corridor(source_dir):
    env = utmsim.FleetEnv(source_dir / CORRIDOR)
    # corridor_low: 30 flights, about 2 in 3 cooperative formation pairs (the lead and its
    # "-friend"); the non-cooperative flights are not agents.
    names = env.possible_agents
    leads = [n for n in names if not n.endswith("-friend")]
    assert len(set(names)) == len(names) == 2 * len(leads) and 15 <= len(leads) < 30
    assert all(n + "-friend" in names for n in leads)
    obs, infos = env.reset(seed=11)
    assert env.agents and set(env.agents) <= set(env.possible_agents)
    assert list(obs) == env.agents and set(infos) == set(obs)
    space = env.observation_space(env.agents[0])
    assert space.shape == (25 + 17 * 8,) and env.action_space(env.agents[0]).n == 6
    # The observations are rows of one array, not copies.
    block = env.last_observations
    assert block.shape == (len(env.agents), env.obs_dim) and block.dtype == np.float32
    for r, a in enumerate(env.agents):
        assert np.shares_memory(obs[a], block) and np.array_equal(obs[a], block[r])

    policy = utmsim.Policy(source_dir / "policy/hero_fleet.ckpt")
    assert policy.set_network and policy.obs_dim == env.obs_dim
    seen = set(env.agents)
    first = len(seen)
    for _ in range(120):
        before = list(env.agents)
        actions = policy.act(obs)
        assert set(actions) == set(before) and all(0 <= a < 6 for a in actions.values())
        obs, rewards, terms, truncs, infos = env.step(actions)
        assert set(before) <= set(obs)
        assert set(obs) == set(rewards) == set(terms) == set(truncs) == set(infos)
        assert all(np.isfinite(r) for r in rewards.values())
        for a in obs:
            assert obs[a].shape == space.shape and np.all(np.isfinite(obs[a]))
            if terms[a]:
                assert infos[a]["status"] in ("landed", "crashed") and a not in env.agents
        assert set(env.agents) == {a for a in obs if infos[a]["status"] == "flying"}
        seen |= set(env.agents)
    assert len(seen) > first  # drones that departed later joined
    m = env.metrics()
    assert m["steps"] == env.step_count >= 120  # plus the steps before the first departure
    assert m["flights"] >= 40 and 0.0 <= m["goal_rate"] <= 1.0


def test_every_observation_lies_in_the_space(source_dir):
    # The zone margins of an intruder at the edge of the sensing range included (the vertical
    # margin is scaled by radius / half-height).
    env = utmsim.FleetEnv(source_dir / "scenarios/corridors/corridor_tube.pbtxt")
    policy = utmsim.Policy(source_dir / "policy/hero_fleet.ckpt")
    obs, _ = env.reset(seed=1)
    checked = 0
    for _ in range(300):
        for a, o in obs.items():
            space = env.observation_space(a)
            bad = (o < space.low) | (o > space.high)
            assert not bad.any(), (a, np.nonzero(bad)[0])
            checked += 1
        obs, *_ = env.step(policy.act(obs) if obs else {})
    assert checked > 3000


def test_array_actions_equal_dict_actions_and_seeds_repeat(source_dir):
    a = utmsim.FleetEnv(source_dir / CORRIDOR, seed=3)
    b = utmsim.FleetEnv(source_dir / CORRIDOR)
    obs_a, _ = a.reset()
    obs_b, _ = b.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(40):
        assert list(obs_a) == list(obs_b)
        np.testing.assert_array_equal(a.last_observations, b.last_observations)
        # One action per returned row; agents that have left get one too and it is ignored.
        moves = rng.integers(0, 6, size=len(obs_a))
        live = set(a.agents)
        obs_a, r_a, *_ = a.step({k: m for k, m in zip(obs_a, moves.tolist()) if k in live})
        obs_b, r_b, *_ = b.step(moves)
        assert r_a == r_b
    np.testing.assert_array_equal(a.positions(), b.positions())
    np.testing.assert_equal(a.metrics(), b.metrics())  # NaN == NaN here
    # The next episode flies the next fleet seed.
    a.reset()
    assert a._core.fleet_seed == 4


def test_step_errors(source_dir):
    env = utmsim.FleetEnv(source_dir / CORRIDOR)
    env.reset()
    with pytest.raises(ValueError, match="no action"):
        env.step({})
    with pytest.raises(ValueError, match="not in possible_agents"):
        env.step({"nobody": 0})
    with pytest.raises(ValueError, match="outside"):
        env.step([7] * len(env.agents))
    with pytest.raises(ValueError, match="three-agent|corridor"):
        utmsim.FleetEnv(source_dir / "scenarios/stock/scenario1.pbtxt")


def test_policy_batches_agree_with_single_decisions(source_dir):
    env = utmsim.FleetEnv(source_dir / CORRIDOR)
    obs, _ = env.reset()
    policy = utmsim.Policy(source_dir / "policy/hero_fleet.ckpt")
    batch = policy.act(env.last_observations)
    assert batch.shape == (len(env.agents),)
    assert [policy.act(o) for o in obs.values()] == batch.tolist()


def test_allowed_moves_restrict_the_policys_actions(source_dir):
    env = utmsim.FleetEnv(source_dir / CORRIDOR)
    env.reset()
    policy = utmsim.Policy(source_dir / "policy/hero_fleet.ckpt")
    free = policy.act(env.last_observations)
    allowed = env.allowed_moves()
    assert allowed.shape == (len(env.agents),) and allowed.dtype == np.uint8
    # Every move allowed: the plain greedy action; one move allowed: that move.
    assert policy.act(env.last_observations, allowed=np.full(len(free), 63)).tolist() == free.tolist()
    only = np.full(len(free), 1 << 2, dtype=np.uint8)
    assert set(policy.act(env.last_observations, allowed=only).tolist()) == {2}
    with pytest.raises(ValueError, match="allows no move"):
        policy.act(env.last_observations, allowed=np.zeros(len(free), dtype=np.uint8))


def test_fleet_policy_rollout_reproduces_utm_sweep(source_dir, utm_binary, tmp_path):
    path = source_dir / CORRIDOR
    subprocess.run([utm_binary, "sweep", str(path), "--densities", "30", "--seeds", "1",
                    "--controller", "fleet", "--interceptor", "pursuit", "--no-plots", "--out",
                    str(tmp_path)], check=True, capture_output=True, cwd=source_dir)
    with open(tmp_path / "sweep_runs.csv") as f:
        (cpp,) = list(csv.DictReader(f))
    env = utmsim.FleetEnv(path)  # seed index 0 at the file's own demand (30 flights)
    policy = utmsim.Policy(source_dir / "policy/hero_fleet.ckpt")
    obs, _ = env.reset()
    guarded = 0
    while env.agents:
        # The drones in the air, in slot order: the batch FleetController::decide forms,
        # through the controller's collision guard.
        allowed = dict(zip(obs.keys(), env.allowed_moves().tolist()))
        guarded += sum(allowed[a] != 63 for a in env.agents)
        obs, *_ = env.step(policy.act({a: obs[a] for a in env.agents}, allowed=allowed))
    assert guarded > 0
    m = env.metrics()
    for key in ("steps", "collisions", "nmac_events", "loss_events", "conflicts",
                "goals_reached", "flights_ended", "geofence_violations"):
        assert m[key] == int(cpp[key]), key
    for key in ("los_pair_time_s", "max_severity", "mean_path_efficiency", "mean_delay_s"):
        assert m[key] == pytest.approx(float(cpp[key]), rel=1e-8, abs=1e-9), key
