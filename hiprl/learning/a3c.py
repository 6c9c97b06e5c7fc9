"""A3C training of the Meta-Controller (and of Learning Only over primitive actions).

The loop, per worker process (Mnih et al. 2016, as the paper trains HIP-RL):
  1. copy the shared weights into the worker's network;
  2. act for up to `rollout_steps` steps of its environment (or to the
     episode's end), carrying the image GRU's state across steps;
  3. n-step returns bootstrapped from the value of the state reached;
     loss = policy gradient with the advantage + value regression
     - entropy bonus + (IQA) the answer's cross entropy on the episode's last state;
  4. clip the gradient, hand it to the shared network, step the shared Adam.
Steps 1-3 are `RolloutWorker.rollout`, step 4 is `apply_rollout`. Workers run
on CPU cores (`workers` processes sharing the model's memory, Hogwild-style;
1 runs in this process), or with `backend="ray"` as Ray actors that return
their gradients to this process (hiprl.learning.a3c_ray); `device` puts each
worker's forward/backward on a GPU when one is asked for.

Everything a run needs to go on is in its checkpoint: weights, optimiser
statistics, step counters, each worker's episode and update counters (the
sampling RNG of update k of worker w is seeded from (seed, w, k), and episode
i of worker w is the factory's deterministic `episode(w, i)`), the learning
curve window in progress and the process RNG states. With one worker a
resumed run is step-for-step the run that was killed, because checkpoints are
taken at episode ends; with several, episodes in flight at the checkpoint
restart from their beginning. Both backends write the same checkpoints, so a
run goes on under either.
"""

from __future__ import annotations

import queue
import random
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.multiprocessing as mp
from torch.nn import functional as F
from tqdm import tqdm

from hiprl.artifacts import CheckpointError, CurveWriter, ExperimentLogger, save_checkpoint
from hiprl.errors import ConfigError
from hiprl.learning.checkpoint import CHECKPOINT_NAME, FORMAT, load_checkpoint
from hiprl.learning.environment import EnvironmentFactory, EpisodeJudgement
from hiprl.learning.network import MetaControllerNetwork, NetworkConfig, answer_loss, observation_inputs
from hiprl.learning.vocabulary import Vocabulary
from hiprl.ray_support import require_ray

# Indices into the shared counter tensor (STOP is a flag: the trainer asks workers to finish).
HIERARCHICAL, ENVIRONMENT, EPISODES, UPDATES, STOP = range(5)
# Indices into each worker's row of the shared per-worker counter tensor.
WORKER_EPISODES, WORKER_UPDATES = range(2)

#: A3C's learning-curve columns, one row per logging window.
CURVE_FIELDS: tuple[str, ...] = (
    "hierarchical_steps", "environment_steps", "episodes", "updates", "wall_seconds",
    "return", "success", "episode_length", "episode_learner_steps",
    "policy_loss", "value_loss", "entropy", "answer_loss",
)


@dataclass(frozen=True)
class A3CConfig:
    total_steps: int = 120_000  # learner steps (hierarchical steps for HIP-RL) to train for
    workers: int = 2  # processes; 1 trains in this process
    rollout_steps: int = 8  # n of the n-step returns
    discount: float = 0.99
    learning_rate: float = 1e-4
    adam_betas: tuple[float, float] = (0.9, 0.999)
    adam_eps: float = 1e-8
    entropy_coef: float = 0.01
    value_coef: float = 0.5
    answer_coef: float = 1.0  # weight of the answer head's cross entropy (IQA)
    max_grad_norm: float = 40.0
    time_limit_s: float | None = None  # stop (with a checkpoint) after this much training wall time
    checkpoint_every: int = 1000  # learner steps between checkpoints
    log_every: int = 20  # episodes per learning-curve row
    seed: int = 0
    device: str = "cpu"  # "cpu", "cuda" or "auto" (cuda when there is one)
    progress: bool = True
    backend: str = "local"  # "local": worker processes; "ray": Ray actors (pip install 'hiprl[ray]')
    ray_address: str | None = None  # backend=ray: the cluster (None: Ray's default, as eval.ray_address)

    def __post_init__(self) -> None:
        positive = ("total_steps", "workers", "rollout_steps", "checkpoint_every", "log_every")
        for name in positive:
            if getattr(self, name) < 1:
                raise ConfigError(f"a3c.{name}={getattr(self, name)}: must be at least 1")
        for name in ("learning_rate", "adam_eps", "max_grad_norm"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"a3c.{name}={getattr(self, name)}: must be positive")
        if self.time_limit_s is not None and self.time_limit_s <= 0:
            raise ConfigError(f"a3c.time_limit_s={self.time_limit_s}: must be positive (or null for no limit)")
        if not 0 <= self.discount <= 1:
            raise ConfigError(f"a3c.discount={self.discount}: must be in [0, 1]")
        if self.device not in ("cpu", "cuda", "auto"):
            raise ConfigError(f"a3c.device={self.device!r}: expected cpu, cuda or auto")
        if self.device == "cuda" and not torch.cuda.is_available():
            raise ConfigError("a3c.device=cuda but no CUDA device is available (use cpu or auto)")
        if self.backend not in ("local", "ray"):
            raise ConfigError(f"a3c.backend={self.backend!r}: expected local or ray")
        if self.backend == "ray":
            require_ray("a3c.backend=ray")

    @property
    def worker_device(self) -> str:
        return "cuda" if self.device == "auto" and torch.cuda.is_available() else self.device.replace("auto", "cpu")


class SharedAdam(torch.optim.Adam):
    """Adam whose moment estimates live in shared memory, so every worker's step
    updates the same statistics (A3C's shared optimiser)."""

    def __init__(self, params, lr: float, betas: tuple[float, float], eps: float) -> None:
        super().__init__(params, lr=lr, betas=betas, eps=eps, foreach=False)
        for group in self.param_groups:
            for p in group["params"]:
                self.state[p] = {
                    "step": torch.zeros(()),
                    "exp_avg": torch.zeros_like(p, memory_format=torch.preserve_format),
                    "exp_avg_sq": torch.zeros_like(p, memory_format=torch.preserve_format),
                }

    def share_memory(self) -> None:
        for state in self.state.values():
            for tensor in state.values():
                tensor.share_memory_()


@dataclass
class TrainingResult:
    checkpoint: Path
    hierarchical_steps: int  # learner steps
    environment_steps: int
    episodes: int
    updates: int
    wall_seconds: float
    curve: list[dict[str, Any]] = field(default_factory=list)


@dataclass
class _Shared:
    """What workers share: the model, the optimiser, the counters, the lock, the message queue."""

    model: MetaControllerNetwork
    optimizer: SharedAdam
    counters: torch.Tensor  # int64 (5,)
    worker_counters: torch.Tensor  # int64 (workers, 2)
    lock: Any
    messages: Any


@dataclass
class RolloutStep:
    """What the loss needs of one step of a rollout (tensors still attached to the graph)."""

    log_prob: torch.Tensor  # of the action taken
    entropy: torch.Tensor  # of the policy at this state
    value: torch.Tensor
    reward: float
    answer_logits: torch.Tensor | None  # (1, len(answers)) or None without an answer head


@dataclass
class LossTerms:
    total: torch.Tensor
    policy: torch.Tensor
    value: torch.Tensor
    entropy: torch.Tensor
    answer: torch.Tensor | None  # only when the rollout ended an IQA episode


def discounted_returns(rewards: list[float], discount: float, bootstrap: float = 0.0) -> list[float]:
    """G_t = r_t + discount * G_{t+1} for each step, with G after the last step = `bootstrap`."""
    returns, running = [], bootstrap
    for reward in reversed(rewards):
        running = reward + discount * running
        returns.append(running)
    return returns[::-1]


def rollout_loss(steps: list[RolloutStep], bootstrap: float, true_answer: int | None,
                 config: A3CConfig) -> LossTerms:
    """A3C's loss over one rollout with n-step returns bootstrapped from `bootstrap`
    (0 when the episode ended). `true_answer` is given only when the rollout ended the
    episode: the answer head learns from the episode's last state and no other."""
    returns = discounted_returns([step.reward for step in steps], config.discount, bootstrap)
    values = torch.stack([step.value for step in steps])
    advantages = torch.tensor(returns, device=values.device) - values
    policy = -(torch.stack([step.log_prob for step in steps]) * advantages.detach()).sum()
    value = 0.5 * advantages.pow(2).sum()
    entropy = torch.stack([step.entropy for step in steps]).sum()
    last_logits = steps[-1].answer_logits
    answer = answer_loss(last_logits, true_answer) if true_answer is not None and last_logits is not None else None
    total = policy + config.value_coef * value - config.entropy_coef * entropy
    if answer is not None:
        total = total + config.answer_coef * answer
    return LossTerms(total, policy, value, entropy, answer)


def _update_seed(seed: int, worker: int, update: int) -> int:
    return int(np.random.SeedSequence([seed, worker, update]).generate_state(1)[0])


@dataclass
class Rollout:
    """What a worker hands the shared optimiser after one rollout: its gradient (on the CPU,
    one entry per parameter, None where the rollout gave it none) and what the trainer logs."""

    gradients: list[torch.Tensor | None]
    learner_steps: int
    environment_steps: int
    losses: dict[str, float | None]  # policy_loss, value_loss, entropy (per step), answer_loss
    episode: dict[str, float] | None  # the episode's stats when the rollout ended it, else None

    @property
    def done(self) -> bool:
        return self.episode is not None


class RolloutWorker:
    """One A3C worker's environment, copy of the network and episode in progress: steps 1-3
    of the loop, the same for worker processes (`_run_worker`) and Ray actors (a3c_ray)."""

    def __init__(self, worker: int, network_config: NetworkConfig, vocabulary: Vocabulary,
                 config: A3CConfig, factory: EnvironmentFactory) -> None:
        self.worker, self.vocabulary, self.config, self.factory = worker, vocabulary, config, factory
        self.device = config.worker_device
        self.env = factory.make_env(worker)
        mismatch = network_config.mismatch(self.env)
        if mismatch is not None:
            raise ConfigError(f"the training environment has {mismatch}")
        self.network = MetaControllerNetwork(network_config).to(self.device)
        self.observation: Any = None  # None: the next rollout starts an episode

    def rollout(self, weights: dict[str, torch.Tensor], update: int, episode: int) -> Rollout:
        """Act from `weights` for up to `rollout_steps` steps, sampling with the RNG of this
        worker's update number `update`; `episode` is the index of the episode to start
        when none is in progress. Returns the clipped gradient of the rollout's loss."""
        config, device, network = self.config, self.device, self.network
        if self.observation is None:
            self.observation = self.env.reset(self.factory.episode(self.worker, episode))
            self.hidden = network.initial_hidden().to(device)
            self.episode_return = 0.0
        network.load_state_dict(weights)
        generator = torch.Generator().manual_seed(_update_seed(config.seed, self.worker, update))
        steps: list[RolloutStep] = []
        done, outcome, environment_steps = False, None, 0
        for _ in range(config.rollout_steps):
            out = network(observation_inputs(self.observation, self.vocabulary, device), self.hidden)
            log_prob_all = F.log_softmax(out.policy_logits, dim=1)
            action = int(torch.multinomial(log_prob_all.exp().cpu(), 1, generator=generator))
            answer = int(out.answer_logits.argmax()) if out.answer_logits is not None else None
            self.observation, reward, done, info = self.env.step(action, answer)
            steps.append(RolloutStep(
                log_prob=log_prob_all[0, action], entropy=-(log_prob_all.exp() * log_prob_all).sum(),
                value=out.value[0], reward=float(reward), answer_logits=out.answer_logits,
            ))
            environment_steps += int(info["primitive_steps"])
            self.episode_return += float(reward)
            self.hidden = out.hidden
            if done:
                outcome = info["outcome"]
                break

        with torch.no_grad():
            bootstrap = 0.0 if done else float(
                network(observation_inputs(self.observation, self.vocabulary, device), self.hidden).value)
        terms = rollout_loss(steps, bootstrap, outcome.true_answer if done else None, config)
        network.zero_grad()
        terms.total.backward()
        torch.nn.utils.clip_grad_norm_(network.parameters(), config.max_grad_norm)
        # The answer head has no gradient in a rollout that did not end an episode.
        gradients = [None if p.grad is None else p.grad.detach().cpu().clone() for p in network.parameters()]
        losses = {"policy_loss": terms.policy.item(), "value_loss": terms.value.item(),
                  "entropy": terms.entropy.item() / len(steps),
                  "answer_loss": terms.answer.item() if terms.answer is not None else None}
        episode_stats = _episode_stats(outcome, self.episode_return) if done else None
        if done:
            self.observation = None
        else:
            self.hidden = self.hidden.detach()
        return Rollout(gradients, len(steps), environment_steps, losses, episode_stats)


def apply_rollout(shared: _Shared, worker: int, rollout: Rollout) -> None:
    """Step 4: step the shared Adam with a worker's gradient, count the rollout and report it
    on the message queue. The caller holds `shared.lock`."""
    for shared_param, grad in zip(shared.model.parameters(), rollout.gradients):
        shared_param.grad = grad
    shared.optimizer.step()
    shared.counters[HIERARCHICAL] += rollout.learner_steps
    shared.counters[ENVIRONMENT] += rollout.environment_steps
    shared.counters[UPDATES] += 1
    shared.worker_counters[worker, WORKER_UPDATES] += 1
    if rollout.done:
        shared.counters[EPISODES] += 1
        shared.worker_counters[worker, WORKER_EPISODES] += 1
    counts = {"hierarchical_steps": int(shared.counters[HIERARCHICAL]),
              "environment_steps": int(shared.counters[ENVIRONMENT]),
              "episodes": int(shared.counters[EPISODES]), "updates": int(shared.counters[UPDATES])}
    shared.messages.put(("update", {**counts, **rollout.losses}))
    if rollout.done:
        shared.messages.put(("episode", {**counts, **rollout.episode}))


def next_rollout(shared: _Shared, worker: int) -> dict[str, int]:
    """The counters a worker's next rollout runs with: its update number (which seeds its
    sampling) and the index of the episode it starts if it has none in progress."""
    return {"update": int(shared.worker_counters[worker, WORKER_UPDATES]),
            "episode": int(shared.worker_counters[worker, WORKER_EPISODES])}


def training_goes_on(shared: _Shared, config: A3CConfig) -> bool:
    return int(shared.counters[HIERARCHICAL]) < config.total_steps and not int(shared.counters[STOP])


def _run_worker(worker: int, shared: _Shared, network_config: NetworkConfig, vocabulary: Vocabulary,
                config: A3CConfig, factory: EnvironmentFactory, after_episode=None, after_update=None) -> None:
    """One A3C worker until the shared step counter reaches `total_steps` (or the trainer says stop).
    In-process training only: `after_episode` lets the trainer log and checkpoint,
    `after_update` lets it stop at its time limit within a long episode."""
    rollouts = RolloutWorker(worker, network_config, vocabulary, config, factory)
    while training_goes_on(shared, config):
        rollout = rollouts.rollout(shared.model.state_dict(), **next_rollout(shared, worker))
        with shared.lock:
            apply_rollout(shared, worker, rollout)
        if after_update is not None:
            after_update()
        if rollout.done and after_episode is not None:
            after_episode()


def _episode_stats(outcome: EpisodeJudgement, episode_return: float) -> dict[str, float]:
    return {"return": episode_return, "success": float(outcome.success),
            "episode_length": float(outcome.primitive_steps), "episode_learner_steps": float(outcome.learner_steps)}


def _worker_process(worker: int, shared: _Shared, network_config: NetworkConfig, vocabulary: Vocabulary,
                    config: A3CConfig, factory: EnvironmentFactory) -> None:
    torch.set_num_threads(1)  # one core per worker: the workers are the parallelism
    try:
        _run_worker(worker, shared, network_config, vocabulary, config, factory)
    except BaseException as error:  # reported to the trainer, which stops the run with it
        shared.messages.put(("error", f"worker {worker}: {type(error).__name__}: {error}\n{traceback.format_exc()}"))
        raise


def _mean(values: list[float | None]) -> float | None:
    present = [v for v in values if v is not None]
    return float(np.mean(present)) if present else None


class _Trainer:
    """The trainer's own process: owns logging, progress and checkpoints."""

    def __init__(self, network_config: NetworkConfig, vocabulary: Vocabulary, config: A3CConfig,
                 factory: EnvironmentFactory, run_dir: Path, task: str, kind: str,
                 resume_from: Path | None, logger: ExperimentLogger | None, metadata: dict[str, Any],
                 initial_weights: dict[str, torch.Tensor] | None = None) -> None:
        self.network_config, self.vocabulary, self.config = network_config, vocabulary, config
        self.factory, self.run_dir, self.task, self.kind = factory, run_dir, task, kind
        self.metadata = metadata
        self.checkpoint_path = run_dir / CHECKPOINT_NAME
        self.curves = CurveWriter(run_dir, CURVE_FIELDS, "hierarchical_steps", logger)
        self.context = mp.get_context("spawn")
        # Worker processes share the model, a lock and a queue; Ray's and a single worker's
        # updates are all applied in this process.
        self.processes = config.backend == "local" and config.workers > 1

        torch.manual_seed(config.seed)
        model = MetaControllerNetwork(network_config)
        optimizer = SharedAdam(model.parameters(), config.learning_rate, config.adam_betas, config.adam_eps)
        self.shared = _Shared(
            model=model, optimizer=optimizer, counters=torch.zeros(5, dtype=torch.int64),
            worker_counters=torch.zeros(config.workers, 2, dtype=torch.int64),
            lock=self.context.Lock() if self.processes else _NoLock(),
            messages=self.context.Queue() if self.processes else queue.SimpleQueue(),
        )
        self.window: dict[str, list[dict[str, Any]]] = {"update": [], "episode": []}
        self.previous_wall_seconds = 0.0
        source = resume_from or (self.checkpoint_path if self.checkpoint_path.is_file() else None)
        if source is not None:
            self._restore(Path(source))
        else:
            if initial_weights is not None:
                model.load_state_dict(initial_weights)
            self.curves.keep_until(-1)
        model.share_memory()
        optimizer.share_memory()
        self.next_checkpoint = (int(self.shared.counters[HIERARCHICAL]) // config.checkpoint_every + 1) * config.checkpoint_every
        self.started = time.monotonic()

    def _restore(self, source: Path) -> None:
        contents = load_compatible_checkpoint(source, self.task, self.kind, self.network_config, self.vocabulary)
        if contents["worker_counters"].shape[0] != self.config.workers:
            raise CheckpointError(f"{source} was trained with a3c.workers={contents['worker_counters'].shape[0]}, "
                                  f"not {self.config.workers}: resume with the same number of workers")
        self.shared.model.load_state_dict(contents["model"])
        self.shared.optimizer.load_state_dict(contents["optimizer"])
        self.shared.counters.copy_(contents["counters"])
        self.shared.counters[STOP] = 0
        self.shared.worker_counters.copy_(contents["worker_counters"])
        self.window = contents["window"]
        self.previous_wall_seconds = contents["wall_seconds"]
        random.setstate(contents["rng"]["python"])
        np.random.set_state(contents["rng"]["numpy"])
        torch.set_rng_state(contents["rng"]["torch"])
        self.curves.keep_until(int(self.shared.counters[HIERARCHICAL]))

    def wall_seconds(self) -> float:
        return self.previous_wall_seconds + time.monotonic() - self.started

    def save(self) -> None:
        save_checkpoint(self.checkpoint_path, {
            "task": self.task, "kind": self.kind,
            "network": self.network_config.to_dict(), "vocabulary": list(self.vocabulary.words),
            "model": self.shared.model.state_dict(), "optimizer": self.shared.optimizer.state_dict(),
            "counters": self.shared.counters.clone(), "worker_counters": self.shared.worker_counters.clone(),
            "window": self.window, "wall_seconds": self.wall_seconds(), "a3c": asdict(self.config),
            "rng": {"python": random.getstate(), "numpy": np.random.get_state(), "torch": torch.get_rng_state()},
            "metadata": self.metadata,
        }, FORMAT)

    def drain(self, wait: float = 0.0) -> None:
        while True:
            try:
                kind, values = self.shared.messages.get(timeout=wait) if wait else self.shared.messages.get_nowait()
            except queue.Empty:
                return
            if kind == "error":
                raise RuntimeError(f"training stopped: {values}")
            self.window[kind].append(values)
            if kind == "episode" and len(self.window["episode"]) >= self.config.log_every:
                self.write_row()

    def write_row(self) -> None:
        episodes, updates = self.window["episode"], self.window["update"]
        if not episodes:
            return
        last = episodes[-1]
        row = {key: last[key] for key in ("hierarchical_steps", "environment_steps", "episodes", "updates")}
        row["wall_seconds"] = round(self.wall_seconds(), 2)
        for key in ("return", "success", "episode_length", "episode_learner_steps"):
            row[key] = _mean([e[key] for e in episodes])
        for key in ("policy_loss", "value_loss", "entropy", "answer_loss"):
            row[key] = _mean([u[key] for u in updates])
        self.curves.write(row)
        self.window = {"update": [], "episode": []}

    def check_time_limit(self) -> None:
        if self.config.time_limit_s is not None and time.monotonic() - self.started >= self.config.time_limit_s:
            self.shared.counters[STOP] = 1

    def service(self, progress: tqdm | None) -> None:
        """Log what workers reported, checkpoint when one is due, stop at the time limit."""
        self.drain()
        self.check_time_limit()
        steps = int(self.shared.counters[HIERARCHICAL])
        if steps >= self.next_checkpoint:
            with self.shared.lock:
                self.drain(wait=0.05 if self.processes else 0.0)
                self.save()
            self.next_checkpoint = (steps // self.config.checkpoint_every + 1) * self.config.checkpoint_every
        if progress is not None:
            progress.n = min(steps, self.config.total_steps)
            progress.set_postfix(episodes=int(self.shared.counters[EPISODES]), refresh=False)
            progress.refresh()

    def run(self) -> TrainingResult:
        progress = tqdm(total=self.config.total_steps, initial=int(self.shared.counters[HIERARCHICAL]),
                        desc=f"train {self.kind} {self.task}", unit="step", disable=not self.config.progress)
        threads = torch.get_num_threads()
        try:
            if self.config.backend == "ray":
                from hiprl.learning.a3c_ray import run_ray_workers

                run_ray_workers(self, progress)
            elif self.config.workers == 1:
                torch.set_num_threads(1)  # tiny per-step batches: more threads only contend
                _run_worker(0, self.shared, self.network_config, self.vocabulary, self.config, self.factory,
                            after_episode=lambda: self.service(progress), after_update=self.check_time_limit)
            else:
                self._run_processes(progress)
            self.drain()
            self.write_row()
            self.save()
        finally:
            torch.set_num_threads(threads)
            progress.close()
        counters = self.shared.counters
        return TrainingResult(
            checkpoint=self.checkpoint_path, hierarchical_steps=int(counters[HIERARCHICAL]),
            environment_steps=int(counters[ENVIRONMENT]), episodes=int(counters[EPISODES]),
            updates=int(counters[UPDATES]), wall_seconds=self.wall_seconds(), curve=self.curves.rows(),
        )

    def _run_processes(self, progress: tqdm) -> None:
        processes = [
            self.context.Process(
                target=_worker_process, daemon=True,
                args=(worker, self.shared, self.network_config, self.vocabulary, self.config, self.factory),
            )
            for worker in range(self.config.workers)
        ]
        for process in processes:
            process.start()
        try:
            while any(process.is_alive() for process in processes):
                self.service(progress)
                time.sleep(0.2)
            self.drain(wait=0.2)
            failed = [p for p in processes if p.exitcode != 0]
            if failed:
                raise RuntimeError(f"training stopped: a worker exited with code {failed[0].exitcode}")
        finally:
            for process in processes:
                if process.is_alive():
                    process.terminate()
                process.join()


class _NoLock:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None


def load_compatible_checkpoint(source: str | Path, task: str, kind: str, network_config: NetworkConfig,
                               vocabulary: Vocabulary) -> dict[str, Any]:
    """A checkpoint's contents, after checking that its network can be loaded into one
    configured as `network_config` over `vocabulary`; CheckpointError (one line) if not."""
    contents = load_checkpoint(source, task=task, kind=kind)
    saved_network = NetworkConfig.from_dict(contents["network"])
    if saved_network != network_config:
        raise CheckpointError(f"{source} holds a network configured differently ({_differences(saved_network, network_config)}); "
                              f"train into a new output directory or use the same network settings")
    if tuple(contents["vocabulary"]) != vocabulary.words:
        raise CheckpointError(f"{source} was trained with another vocabulary; train into a new output directory")
    return contents


def _differences(saved: NetworkConfig, wanted: NetworkConfig) -> str:
    a, b = saved.to_dict(), wanted.to_dict()
    return ", ".join(f"{key}: {a[key]} vs {b[key]}" for key in a if a[key] != b[key])


def train(network_config: NetworkConfig, vocabulary: Vocabulary, config: A3CConfig,
          factory: EnvironmentFactory, run_dir: str | Path, task: str, kind: str = "hiprl",
          resume_from: str | Path | None = None, logger: ExperimentLogger | None = None,
          metadata: dict[str, Any] | None = None,
          initial_weights: dict[str, torch.Tensor] | None = None) -> TrainingResult:
    """Train until `config.total_steps` learner steps, checkpointing into `run_dir/checkpoint.pt`.

    Resumes from `resume_from`, or else from `run_dir`'s own checkpoint when it has one;
    a fresh run starts from `initial_weights` when given (a warm start), else from a
    seeded initialisation. `kind` is the controller name the checkpoint is for
    ("hiprl" or "learning_only").
    """
    trainer = _Trainer(network_config, vocabulary, config, factory, Path(run_dir), task, kind,
                       Path(resume_from) if resume_from is not None else None, logger, dict(metadata or {}),
                       initial_weights)
    return trainer.run()
