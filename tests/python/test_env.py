"""utmsim.Env: the three-agent template with Gymnasium's API (tools/python/hero_env.h)."""

import json
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

utmsim = pytest.importorskip("utmsim")

SCENARIO = "scenarios/stock/scenario1.pbtxt"


def fly_policy(env, policy, seed, episodes):
    """Episodes flown by `policy` from reset(seed); the Hero's positions of every step."""
    tracks = []
    for k in range(episodes):
        obs, info = env.reset(seed=seed if k == 0 else None)
        track = [env.positions()]
        done = False
        while not done:
            obs, reward, terminated, truncated, info = env.step(policy.act(obs))
            track.append(env.positions())
            done = terminated or truncated
        tracks.append(np.stack(track))
    return tracks


def fcd_tracks(path, ids, hero, episodes):
    """Positions per episode, step and drone (ids order; NaN while a drone is not in the air)
    from `utm run`'s FCD output; an episode's steps are those with its Hero."""
    tracks = [[] for _ in range(episodes)]
    for step in ET.parse(path).getroot().iter("timestep"):
        seen = {v.get("id"): v for v in step.iter("vehicle")}
        for k in range(episodes):
            suffix = f"_e{k}" if episodes > 1 else ""
            rows = [seen.get(i + suffix) for i in ids]
            if rows[hero] is not None:
                tracks[k].append([[float(v.get(c)) if v is not None else np.nan for c in "xyz"]
                                  for v in rows])
    return [np.array(t) for t in tracks]


def test_policy_rollout_reproduces_utm_run(source_dir, utm_binary, tmp_path):
    # The stock file's Hero is shielded (policy/hero_robust_shielded.ckpt); utmsim.Policy is the
    # network alone, so the copy flown here names the network's checkpoint.
    network = source_dir / "policy/hero_robust.ckpt"
    text = (source_dir / SCENARIO).read_text()
    path = tmp_path / "scenario1_network.pbtxt"
    path.write_text(text.replace('"../../policy/hero_robust_shielded.ckpt"', f'"{network}"')
                    .replace('"../../policy/', f'"{source_dir}/policy/'))
    seed, episodes = 7, 3
    env = utmsim.Env(path)
    policy = utmsim.Policy(network)
    assert env.layout == policy.layout
    tracks = fly_policy(env, policy, seed, episodes)

    fcd = tmp_path / "run.fcd.xml"
    out = subprocess.run([utm_binary, "run", str(path), "--seed", str(seed), "--episodes",
                          str(episodes), "--json", "--fcd-output", str(fcd)],
                         check=True, capture_output=True, text=True, cwd=tmp_path)
    assert env.summary() == json.loads(out.stdout)
    # Every drone's trajectory at every step, to the FCD's millimetres.
    for python, cpp in zip(tracks, fcd_tracks(fcd, env.agent_ids, env.hero_index, episodes)):
        assert python.shape == cpp.shape
        flew = ~np.isnan(cpp)
        assert flew[:, env.hero_index].all()
        np.testing.assert_allclose(python[flew], cpp[flew], atol=6e-4, rtol=0)


def test_random_rollout_of_1000_steps_stays_valid(source_dir):
    env = utmsim.Env(source_dir / SCENARIO)
    space = env.observation_space
    assert space.shape == (env._core.obs_dim,) and space.dtype == np.float32
    assert env.action_space.n == 6 and len(env.features) == space.shape[0]
    env.action_space.seed(3)
    obs, info = env.reset(seed=11)
    episodes, outcomes = 0, set()
    for _ in range(1000):
        assert obs.shape == space.shape and obs.dtype == np.float32 and np.all(np.isfinite(obs))
        assert space.contains(obs), env.features[np.argmax((obs < space.low) | (obs > space.high))]
        action = env.action_space.sample()
        assert env.action_space.contains(action)
        obs, reward, terminated, truncated, info = env.step(action)
        assert np.isfinite(reward) and isinstance(terminated, bool) and isinstance(truncated, bool)
        assert not (terminated and truncated)
        if terminated or truncated:
            outcome = info["episode_summary"]["outcome"]
            assert outcome in ("goal", "collision", "timeout")
            outcomes.add(outcome)
            episodes += 1
            obs, info = env.reset()
            assert info["episode_index"] == episodes
    assert episodes >= 2
    summary = env.summary()
    assert summary["episodes"] == episodes
    assert summary["goals"] + summary["collisions"] + summary["timeouts"] == episodes


@pytest.mark.parametrize("layout", ["paper", "ego"])
def test_every_observation_lies_in_the_space(source_dir, layout):
    # The bounds hold with the GPS noise on the own position (widened by its largest draw).
    env = utmsim.Env(source_dir / SCENARIO, layout=layout)
    rng = np.random.default_rng(5)
    obs, _ = env.reset(seed=2)
    for _ in range(1500):
        bad = (obs < env.observation_space.low) | (obs > env.observation_space.high)
        assert not bad.any(), [env.features[k] for k in np.nonzero(bad)[0]]
        obs, _, terminated, truncated, _ = env.step(int(rng.integers(6)))
        if terminated or truncated:
            obs, _ = env.reset()


def test_same_seed_same_episode(source_dir):
    a, b = utmsim.Env(source_dir / SCENARIO), utmsim.Env(source_dir / SCENARIO, seed=5)
    obs_a, _ = a.reset(seed=5)
    obs_b, _ = b.reset()
    rng = np.random.default_rng(0)
    for action in rng.integers(0, 6, size=60):
        np.testing.assert_array_equal(obs_a, obs_b)
        obs_a, r_a, *_ = a.step(action)
        obs_b, r_b, *_ = b.step(action)
        assert r_a == r_b
    assert not np.array_equal(a.reset(seed=6)[0], b.reset(seed=5)[0])


def test_errors(source_dir):
    with pytest.raises(ValueError, match="corridor scenario"):
        utmsim.Env(source_dir / "scenarios/corridors/corridor_low.pbtxt")
    with pytest.raises(ValueError, match="layout"):
        utmsim.Env(source_dir / SCENARIO, layout="polar")
    env = utmsim.Env(source_dir / SCENARIO, layout="paper")
    assert env.observation_space.shape == (36,)
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(0)
    env.reset()
    with pytest.raises(ValueError, match="outside"):
        env.step(6)


def test_policy_refuses_a_shielded_checkpoint(source_dir, utm_binary, tmp_path):
    shielded = tmp_path / "shielded.ckpt"
    subprocess.run([utm_binary, "shield", "--hero", str(source_dir / "policy/hero_robust.ckpt"),
                    "--out", str(shielded)], check=True, capture_output=True)
    with pytest.raises(ValueError, match="evasion shield"):
        utmsim.Policy(str(shielded))
    # The shipped final Hero carries a predictive shield.
    with pytest.raises(ValueError, match="predictive shield"):
        utmsim.Policy(str(source_dir / "policy/hero_robust_shielded.ckpt"))
