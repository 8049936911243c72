"""utmsim: the UTM corridor simulator from Python (docs/python.md).

- ``Env(path, seed=None)``: a three-agent scenario file as a single-agent environment with
  Gymnasium's API (the Hero is the agent; the Friend and the Adversary fly their scenario
  controllers). An episode is exactly the one ``utm run`` flies with the same seed.
- ``FleetEnv(path, seed=None)``: a corridor scenario file as a multi-agent environment with
  PettingZoo's Parallel API (every cooperative drone is an agent).
- ``Policy(checkpoint)``: greedy actions of a trained policy, one observation or a batch.

Gymnasium and PettingZoo are not imported: ``Box`` and ``Discrete`` below describe the spaces
with the attributes and methods of theirs (shape, dtype, low, high / n, start, sample,
contains, seed).
"""

import json

import numpy as np

from . import _core

__all__ = ["Box", "Discrete", "Env", "FleetEnv", "Policy", "NUM_ACTIONS", "ACTIONS"]

#: The six discrete moves of every drone (utm/actions.h), by action index.
ACTIONS = ("forward_climb", "forward_level", "forward_descend", "strafe_left", "strafe_right",
           "backward")
NUM_ACTIONS = len(ACTIONS)

# utm::AgentStatus, by value.
_STATUS = ("flying", "landed", "crashed", "inactive", "scheduled")


class Box:
    """A box in R^n (gymnasium.spaces.Box's attributes and methods)."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low)
        self.shape = tuple(shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        return self.np_random.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return bool(x.shape == self.shape and np.can_cast(x.dtype, self.dtype) and
                    np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Discrete:
    """{start, ..., start + n - 1} (gymnasium.spaces.Discrete's attributes and methods)."""

    def __init__(self, n, seed=None, start=0):
        self.n = int(n)
        self.start = int(start)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        return np.int64(self.start + self.np_random.integers(self.n))

    def contains(self, x):
        if isinstance(x, (bool, np.bool_)) or not np.issubdtype(np.asarray(x).dtype, np.integer):
            return False
        return bool(np.asarray(x).shape == () and self.start <= x < self.start + self.n)

    __contains__ = contains

    def __repr__(self):
        if self.start == 0:
            return f"Discrete({self.n})"
        return f"Discrete({self.n}, start={self.start})"


def _path(p):
    """A path argument as the core takes it (None stays None)."""
    return None if p is None else str(p)


def _feature_box(features):
    """The Box of a feature schema (name, group, unit, lo, hi per feature)."""
    low = np.array([f[3] for f in features], dtype=np.float32)
    high = np.array([f[4] for f in features], dtype=np.float32)
    return Box(low, high, dtype=np.float32)


class Env:
    """A three-agent scenario file with Gymnasium's Env API; the Hero is the agent.

    ``layout`` selects the Hero's observation ("paper": 36-D, "ego": 39-D); by default the
    layout of the Hero's policy checkpoint in the file, else "paper". Seeding follows
    ``utm run``: ``reset(seed=s)`` flies episode 0 of base seed s, each later ``reset()`` the
    next episode, so episode k equals episode k of ``utm run --seed s --episodes N``. The first
    base seed is ``seed``, or the scenario's own. Rewards and termination: docs/python.md.
    """

    metadata = {"render_modes": []}
    render_mode = None
    spec = None

    def __init__(self, path, seed=None, layout=None):
        self._core = _core.HeroEnv(str(path), seed, layout)
        self.features = [f[0] for f in self._core.features]
        self.observation_space = _feature_box(self._core.features)
        self.action_space = Discrete(NUM_ACTIONS)

    @property
    def unwrapped(self):
        return self

    @property
    def layout(self):
        return self._core.layout

    def reset(self, seed=None, options=None):
        obs = self._core.reset(seed)
        return obs, {"episode_index": self._core.episode, "seed": self._core.episode_seed}

    def step(self, action):
        obs, reward, terminated, truncated = self._core.step(int(action))
        info = {"step": self._core.step_count}
        if terminated or truncated:
            info["episode_summary"] = self._core.episode_summary()
        return obs, reward, terminated, truncated, info

    def summary(self):
        """The summary of the episodes finished since the last seeding, as ``utm run --json``
        prints it (same keys and values)."""
        return json.loads(self._core.summary_json())

    def episode_summary(self):
        """The current episode so far: outcome ("running", "goal", "collision", "timeout"),
        steps, closest approaches [m], geofence violations, adversary passes."""
        return self._core.episode_summary()

    def positions(self):
        """True positions [m] of every drone, (n, 3), in the order of ``agent_ids``."""
        return self._core.positions()

    @property
    def agent_ids(self):
        """Drone ids (FCD vehicle ids) in the scenario's order."""
        return self._core.agent_ids

    @property
    def hero_index(self):
        """Index of the Hero in ``agent_ids``."""
        return self._core.hero_index

    def render(self):
        return None

    def close(self):
        pass


class FleetEnv:
    """A corridor scenario file with PettingZoo's Parallel API; every cooperative drone is an
    agent (named by its drone id), flying the six moves.

    ``agents`` are the cooperative drones in the air: drones join when they depart and leave
    when they land (terminated), crash (terminated) or the run reaches its step limit
    (truncated). Observations are the multi-intruder observation of the fleet policy
    (``obs_dim`` = 25 + 17 * max_intruders floats): ``reset`` and ``step`` build them directly in
    one new (n, obs_dim) float32 array (``last_observations``), and the dict values are row views
    of it (no copies; the array is not reused by later steps). ``step`` also takes the actions as
    an integer array with one entry per row of ``last_observations`` (entries of agents no longer
    in ``agents`` are ignored), so ``env.step(policy.act(env.last_observations))`` steps the
    whole fleet without dicts.

    Non-cooperative drones fly their routes; interceptors chase in scripted pursuit, or fly the
    Adversary checkpoint ``interceptor_policy``. Seeding: episode k after ``reset(seed=s)`` flies
    the fleet of seed s + k (seed index k of ``utm sweep`` at the file's demand); the first base
    seed is ``seed``, or the corridor's own.
    """

    metadata = {"name": "utmsim_fleet_v0", "render_modes": [], "is_parallelizable": True}
    render_mode = None

    def __init__(self, path, seed=None, max_intruders=8, interceptor_policy=None):
        self._attach(_core.FleetEnv(str(path), seed, max_intruders, _path(interceptor_policy)),
                     seed)

    def _attach(self, core, seed):
        self._core = core
        self._action_space = Discrete(NUM_ACTIONS)
        self._fresh = False
        self._start(seed)
        self._fresh = True  # the first reset() without a seed flies this episode

    @classmethod
    def synthetic(cls, drones, density_per_km2=1000.0, interceptor_share=0.05, seed=42,
                  max_intruders=8, interceptor_policy=None):
        """The synthetic fleet of ``utm bench-fleet``: ``drones`` drones at constant density,
        cooperative formation pairs cruising straight routes plus interceptors."""
        env = cls.__new__(cls)
        env._attach(_core.FleetEnv.synthetic(drones, density_per_km2, interceptor_share, seed,
                                             max_intruders, _path(interceptor_policy)), seed)
        return env

    def _start(self, seed):
        if not self._fresh or seed is not None:
            self._core.reset(seed)
        self._fresh = False
        self.possible_agents = self._core.names
        self._index = {name: a for a, name in enumerate(self.possible_agents)}
        self._obs_space = _feature_box(self._core.features)
        self.observation_spaces = {a: self._obs_space for a in self.possible_agents}
        self.action_spaces = {a: self._action_space for a in self.possible_agents}
        self._live = np.flatnonzero(self._core.statuses() == 0).astype(np.int32)
        self.agents = [] if self._core.done else [self.possible_agents[a] for a in self._live]

    @property
    def obs_dim(self):
        return self._core.obs_dim

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    @property
    def num_agents(self):
        return len(self.agents)

    def observation_space(self, agent):
        return self._obs_space

    def action_space(self, agent):
        return self._action_space

    def _observe(self, rows):
        self._rows = rows
        self.last_observations = self._core.observe(rows)
        return {self.possible_agents[a]: self.last_observations[r] for r, a in enumerate(rows)}

    def reset(self, seed=None, options=None):
        self._start(seed)
        obs = self._observe(self._live)
        return obs, {a: {} for a in obs}

    def step(self, actions):
        self._fresh = False
        live = self._live
        act = np.zeros(len(self.possible_agents), dtype=np.int32)
        if isinstance(actions, dict):
            unknown = [a for a in actions if a not in self._index]
            if unknown:
                raise ValueError(f"actions for agents not in possible_agents: {unknown[:5]}")
            for name, a in actions.items():
                act[self._index[name]] = a
            missing = [self.possible_agents[a] for a in live
                       if self.possible_agents[a] not in actions]
            if missing:
                raise ValueError(f"no action for live agents {missing[:5]} ({len(missing)} in all)")
        else:
            arr = np.asarray(actions)
            if arr.shape != (len(self._rows),):
                raise ValueError(f"actions: expected one per row of last_observations "
                                 f"({len(self._rows)}), got shape {arr.shape}")
            act[self._rows] = arr
        rewards = self._core.step(act)
        status = self._core.statuses()
        done = self._core.done
        now = np.flatnonzero(status == 0).astype(np.int32)
        rows = np.union1d(live, now).astype(np.int32)
        obs = self._observe(rows)
        rew, term, trunc, infos = {}, {}, {}, {}
        for a in rows:
            name = self.possible_agents[a]
            rew[name] = float(rewards[a])
            s = int(status[a])
            term[name] = s in (1, 2)
            trunc[name] = done and s == 0
            infos[name] = {"status": _STATUS[s]}
        self._live = now
        self.agents = [] if done else [self.possible_agents[a] for a in now]
        return obs, rew, term, trunc, infos

    def allowed_moves(self):
        """The moves the collision guard of ``utm sweep --controller fleet`` allows each row of
        ``last_observations`` in the current state: an (n,) uint8 array of bit masks (bit a =
        action a; 63 = every move, also for agents no longer flying). ``policy.act(obs,
        allowed=env.allowed_moves())`` then flies the guarded policy, as the fleet controller
        does (docs/fleet-policy.md)."""
        return self._core.allowed_moves(self._rows)

    def metrics(self):
        """The run's UTM metrics so far (utm::RunMetrics: conflicts, LoS, NMAC, collisions,
        severity, intrusion prevention rate, goal rate, path efficiency, delay); final once the
        run is over."""
        return self._core.metrics()

    def positions(self):
        """True positions [m] of every drone of the fleet (all kinds), (drones, 3)."""
        return self._core.positions()

    @property
    def done(self):
        return self._core.done

    @property
    def step_count(self):
        return self._core.step_count

    def state(self):
        raise NotImplementedError("FleetEnv has no global state observation")

    def render(self):
        return None

    def close(self):
        pass


class Policy:
    """Greedy actions of a trained checkpoint (.ckpt).

    ``act(obs)``: a 1-D observation gives one int (for MLP policies exactly the decision of
    ``utm run``); an (N, D) array gives N actions from one batched forward pass; a dict of
    observations (FleetEnv) gives a dict of actions. MLP policies (Hero, Adversary) read Env's
    observation in their layout; set-network policies (policy/hero_fleet.ckpt) FleetEnv's.
    """

    def __init__(self, checkpoint):
        self._core = _core.Policy(str(checkpoint))

    @property
    def obs_dim(self):
        return self._core.obs_dim

    @property
    def num_actions(self):
        return self._core.num_actions

    @property
    def layout(self):
        return self._core.layout

    @property
    def role(self):
        return self._core.role

    @property
    def set_network(self):
        return self._core.set_network

    def act(self, obs, allowed=None):
        """``allowed`` (set-network policies): the allowed-move bit masks of the observations
        (FleetEnv.allowed_moves(): an array aligned with the rows, or for a dict of
        observations a dict or an array in the dict's order); each action is then the highest
        logit among its allowed moves."""
        if isinstance(obs, dict):
            if not obs:
                return {}
            rows = np.stack(list(obs.values()))
            if allowed is None:
                actions = self._core.act_batch(rows)
            else:
                if isinstance(allowed, dict):
                    allowed = [allowed[a] for a in obs]
                actions = self._core.act_batch_allowed(rows, np.asarray(allowed, dtype=np.uint8))
            return dict(zip(obs.keys(), actions.tolist()))
        obs = np.asarray(obs, dtype=np.float32)
        if obs.ndim == 1:
            if allowed is not None:
                return int(self._core.act_batch_allowed(
                    obs[None, :], np.asarray([allowed], dtype=np.uint8))[0])
            return self._core.act_one(obs)
        if obs.ndim == 2:
            if allowed is not None:
                return self._core.act_batch_allowed(obs, np.asarray(allowed, dtype=np.uint8))
            return self._core.act_batch(obs)
        raise ValueError(f"act takes a (D,) or (N, D) observation, not shape {obs.shape}")
