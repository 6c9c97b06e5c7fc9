"""A3C's workers as Ray actors (`a3c.backend=ray`): asynchronous advantage actor-critic with a
parameter server.

Ray actors share no memory (they may run on other machines), so the trainer's process is the
parameter server. Each actor holds its own environment and copy of the network and runs
`RolloutWorker.rollout`, steps 1-3 of the loop exactly as a local worker process does, from the
weights it was sent, and returns the clipped gradient. The trainer applies each gradient as it
arrives (`ray.wait`) with the shared Adam (`apply_rollout`, as a local worker does), logs it,
checkpoints when one is due and sends that actor the new weights for its next rollout:

    send every worker the weights
    while rollouts are in flight:
        take the first finished; apply its gradient; count, log, checkpoint
        unless training is over, send that worker the new weights

Hyperparameters, counters, learning curves and checkpoints are the local backend's, so a
checkpoint of either backend resumes under the other; with one worker a run is step-for-step
the local one. The actors are built from the same picklable factory as worker processes; on a
cluster every node needs hiprl installed.
"""

from __future__ import annotations

from typing import Any

import torch
from tqdm import tqdm

from hiprl.errors import HiprlError
from hiprl.learning.a3c import Rollout, RolloutWorker, _Trainer, apply_rollout, next_rollout, training_goes_on
from hiprl.ray_support import ray_actor_cpus, ray_session


class _RolloutActor:
    """A RolloutWorker in a Ray actor, built on the first rollout (so that a failure to build it,
    such as an environment that does not fit the network, is that call's error)."""

    def __init__(self, *worker_args: Any) -> None:
        torch.set_num_threads(1)  # one core per worker, as worker processes
        self.worker_args, self.worker = worker_args, None

    def rollout(self, weights: dict[str, torch.Tensor], update: int, episode: int) -> Rollout:
        if self.worker is None:
            self.worker = RolloutWorker(*self.worker_args)
        return self.worker.rollout(weights, update, episode)


def run_ray_workers(trainer: _Trainer, progress: tqdm | None) -> None:
    """Train with `a3c.workers` Ray actors until `total_steps` (or the time limit)."""
    config, shared = trainer.config, trainer.shared
    with ray_session(config.ray_address, "a3c.backend=ray") as ray:
        gpus = 1 / config.workers if config.worker_device == "cuda" else 0
        actor_class = ray.remote(num_cpus=ray_actor_cpus(ray, config.workers), num_gpus=gpus)(_RolloutActor)
        actors = [actor_class.remote(worker, trainer.network_config, trainer.vocabulary, config, trainer.factory)
                  for worker in range(config.workers)]
        in_flight: dict[Any, int] = {}  # rollout result -> worker

        def send(worker: int) -> None:
            weights = ray.put(shared.model.state_dict())
            in_flight[actors[worker].rollout.remote(weights, **next_rollout(shared, worker))] = worker

        try:
            for worker in range(config.workers):
                if training_goes_on(shared, config):
                    send(worker)
            while in_flight:
                [ready], _ = ray.wait(list(in_flight), num_returns=1)
                worker = in_flight.pop(ready)
                rollout = _result(ray, ready, worker)
                apply_rollout(shared, worker, rollout)
                if rollout.done or config.workers > 1:
                    trainer.service(progress)  # log, checkpoint when due, stop at the time limit
                else:  # one worker checkpoints at episode ends, as in-process training: exact resumes
                    trainer.check_time_limit()
                if training_goes_on(shared, config):
                    send(worker)
        finally:
            for actor in actors:
                ray.kill(actor)


def _result(ray: Any, ready: Any, worker: int) -> Rollout:
    try:
        return ray.get(ready)
    except ray.exceptions.RayTaskError as error:
        if isinstance(error.cause, HiprlError):  # a one-line error, as the local backend gives it
            raise error.cause from None
        raise RuntimeError(f"training stopped: worker {worker}: {type(error.cause).__name__}: {error.cause}") from error
    except ray.exceptions.RayError as error:
        first = str(error).strip().splitlines()[0]
        raise RuntimeError(f"training stopped: worker {worker}: {type(error).__name__}: {first}") from error
