#!/usr/bin/python3
"""learner_vs_pytorch: the learner's DDPG update and inference against the same maths in PyTorch.

Runs build/bin/learner_bench (C++, Eigen) and then the same work in PyTorch, alternately, in
--pairs pairs on one thread each, and prints one line per measurement and a summary with the
medians and the ratios (C++ / PyTorch). The PyTorch side takes the network shapes, batch,
return steps and task dimensions from learner_bench's own JSON, so both sides always measure
the default network of deploy/config/learner.pbtxt.

What one PyTorch update does, as Ddpg::Update and HerSampler::Sample do (learner/learning/):
  sampling    a uniform transition of a replay of 100 episodes x 300 steps (the replay
              learner_bench fills), its goal relabelled to a future achieved goal with
              probability 0.8 (HER "future", k = 4), the n-step return recomputed for that goal
              with the task's sparse reward (-1 per step, +1 on success within 15 mm), cut at
              the first success or the episode's end; all of it vectorised over the batch
  inputs      normalised with fixed statistics and clipped to +-5
  targets     target actor and target critic forward, clipped to the return's bounds
  critic      forward, mean squared error, backward, Adam (lr 1e-3)
  actor       forward, critic forward on its actions, -Q + l2 * a^2, backward with the
              critic's parameters frozen (no parameter gradients computed for them, as the C++
              side skips them), Adam (lr 1e-3)
  Polyak      every target_update_every_updates updates (40), polyak 0.95
PyTorch gets its fastest settings: one intra-op and one inter-op thread (the C++ learner is one
thread), inference_mode for the targets and for acting, set_to_none gradients, and Adam's
foreach kernels where they are faster (both are measured; the faster is reported).
Goal inputs on the PyTorch side are the first goal-input coordinates of the goal, a stand-in
for the task's projection: the same sizes, a negligible share of the cost either way.

Needs PyTorch for Python 3 (Debian 12: apt-get install python3-torch python3-numpy) and, for a
fair comparison, an optimised BLAS under it: Debian's PyTorch multiplies through libblas.so.3,
which is the slow reference BLAS unless OpenBLAS is installed (apt-get install
libopenblas0-pthread) or LD_LIBRARY_PATH points at one. The BLAS PyTorch loaded is printed, with
a warning when it is the reference one. PyTorch is this benchmark's only: nothing else in gwnav
uses Python or PyTorch, and the C++ learner does not use BLAS (Eigen's own kernels).

Usage: tests/bench/learner_vs_pytorch.py [--learner-bench PATH] [--seconds S] [--pairs N]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

# One thread before torch loads its OpenMP / BLAS runtime.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

REPO_ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def fail(message):
    print(f"learner_vs_pytorch: {message}", file=sys.stderr)
    sys.exit(1)


def positive(kind):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a number")
        if value <= 0:
            raise argparse.ArgumentTypeError(f"'{text}' must be > 0")
        return value
    return parse


def loaded_blas():
    """The BLAS shared objects this process has mapped (PyTorch's, once it has multiplied)."""
    with open("/proc/self/maps") as maps:
        paths = {line.split()[-1] for line in maps if "blas" in line.split()[-1].lower()}
    return sorted(paths)


def run_learner_bench(path, seconds):
    try:
        out = subprocess.run([path, "--seconds", str(seconds)], check=True, capture_output=True,
                             text=True, timeout=60 + 10 * seconds).stdout
    except FileNotFoundError:
        fail(f"no learner_bench at {path} (build first: deploy/test.sh, or --learner-bench PATH)")
    except subprocess.CalledProcessError as e:
        fail(f"{path} failed with exit code {e.returncode}: {e.stderr.strip()}")
    except subprocess.TimeoutExpired:
        fail(f"{path} did not finish within {60 + 10 * seconds} s")
    lines = [line for line in out.splitlines() if line.startswith("{")]
    if not lines:
        fail(f"{path} printed no JSON object: {out.strip()!r}")
    figures = json.loads(lines[-1])
    for key in ("updates_per_s", "inference_us", "forward_batch_us", "batch", "hidden",
                "observation", "goal", "action", "return_steps"):
        if key not in figures:
            fail(f"learner_bench's JSON has no '{key}': {lines[-1]}")
    return figures


class PyTorchDdpg:
    """The learner's update (see the module docstring) in PyTorch, on one thread."""

    EPISODES, STEPS = 100, 300
    GOAL = 3  # reward-form goal: the tip position, 3-D
    SUCCESS_RADIUS, STEP_REWARD, SUCCESS_REWARD = 15.0, -1.0, 1.0
    GAMMA, POLYAK, ACTION_L2, LEARNING_RATE = 0.99, 0.95, 1.0, 1e-3
    TARGET_EVERY, RELABEL_PROBABILITY, CLIP = 40, 0.8, 5.0

    def __init__(self, torch, dims, foreach):
        self.torch = torch
        nn = torch.nn
        self.o, self.g, self.a = dims["observation"], dims["goal"], dims["action"]
        self.batch, self.n = dims["batch"], max(1, dims["return_steps"])
        hidden = dims["hidden"]
        if self.g > self.GOAL:
            fail(f"goal input {self.g} > {self.GOAL}: the stand-in projection needs a 3-D goal")

        def mlp(inputs, outputs, tanh):
            layers, width = [], inputs
            for units in hidden:
                layers += [nn.Linear(width, units), nn.ReLU()]
                width = units
            layers.append(nn.Linear(width, outputs))
            if tanh:
                layers.append(nn.Tanh())
            return nn.Sequential(*layers)

        torch.manual_seed(1)
        self.actor = mlp(self.o + self.g, self.a, True)
        self.critic = mlp(self.o + self.g + self.a, 1, False)
        self.actor_target = mlp(self.o + self.g, self.a, True)
        self.critic_target = mlp(self.o + self.g + self.a, 1, False)
        self.actor_target.load_state_dict(self.actor.state_dict())
        self.critic_target.load_state_dict(self.critic.state_dict())
        for p in list(self.actor_target.parameters()) + list(self.critic_target.parameters()):
            p.requires_grad_(False)
        self.actor_adam = torch.optim.Adam(self.actor.parameters(), lr=self.LEARNING_RATE,
                                           foreach=foreach)
        self.critic_adam = torch.optim.Adam(self.critic.parameters(), lr=self.LEARNING_RATE,
                                            foreach=foreach)

        # A replay like learner_bench's: random observations and a random-walk tip.
        e, t = self.EPISODES, self.STEPS
        self.observations = torch.rand(e, t + 1, self.o) * 2 - 1
        self.actions = torch.rand(e, t, self.a) * 2 - 1
        self.achieved = torch.cumsum(torch.randn(e, t + 1, self.GOAL) * 3.0, dim=1)
        self.goals = self.achieved[:, -1, :] + torch.randn(e, self.GOAL) * 10.0
        self.mean_in = torch.zeros(self.o + self.g)
        self.inv_std_in = torch.ones(self.o + self.g)
        self.low = min(self.STEP_REWARD, self.STEP_REWARD + self.SUCCESS_REWARD, 0.0) / (1 - self.GAMMA)
        self.high = max(self.STEP_REWARD, self.STEP_REWARD + self.SUCCESS_REWARD, 0.0) / (1 - self.GAMMA)
        self.updates = 0

    def normalise(self, x):
        return ((x - self.mean_in) * self.inv_std_in).clamp_(-self.CLIP, self.CLIP)

    def sample(self):
        torch, b, t_max = self.torch, self.batch, self.STEPS
        e = torch.randint(self.EPISODES, (b,))
        t = torch.randint(t_max, (b,))
        relabel = torch.rand(b) < self.RELABEL_PROBABILITY
        future = t + 1 + (torch.rand(b) * (t_max - t)).long()
        goal = torch.where(relabel.unsqueeze(1), self.achieved[e, future], self.goals[e])
        ret = torch.zeros(b)
        discount = torch.ones(b)
        alive = torch.ones(b, dtype=torch.bool)
        reached = torch.zeros(b, dtype=torch.bool)
        nxt = t + 1
        r2 = self.SUCCESS_RADIUS ** 2
        for k in range(self.n):
            step = t + 1 + k
            valid = alive & (step <= t_max)
            step_c = step.clamp(max=t_max)
            hit = ((self.achieved[e, step_c] - goal) ** 2).sum(1) < r2
            reward = self.STEP_REWARD + self.SUCCESS_REWARD * hit.float()
            ret = torch.where(valid, ret + discount * reward, ret)
            nxt = torch.where(valid, step_c, nxt)
            reached = reached | (valid & hit)
            discount = torch.where(valid, discount * self.GAMMA, discount)
            alive = valid & ~hit & (step < t_max)
        discount = torch.where(reached, torch.zeros_like(discount), discount)
        goal_in = goal[:, :self.g]
        x = self.normalise(torch.cat([self.observations[e, t], goal_in], 1))
        x_next = self.normalise(torch.cat([self.observations[e, nxt], goal_in], 1))
        return x, self.actions[e, t], ret, discount, x_next

    def update(self):
        torch = self.torch
        x, actions, ret, discount, x_next = self.sample()
        with torch.inference_mode():
            next_q = self.critic_target(torch.cat([x_next, self.actor_target(x_next)], 1)).squeeze(1)
            y = (ret + discount * next_q).clamp_(self.low, self.high)
        y = y.clone()  # an ordinary tensor: inference tensors cannot enter autograd
        q = self.critic(torch.cat([x, actions], 1)).squeeze(1)
        critic_loss = ((q - y) ** 2).mean()
        self.critic_adam.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_adam.step()

        self.critic.requires_grad_(False)
        pi = self.actor(x)
        actor_loss = -self.critic(torch.cat([x, pi], 1)).mean() + self.ACTION_L2 * (pi ** 2).mean()
        self.actor_adam.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_adam.step()
        self.critic.requires_grad_(True)

        self.updates += 1
        if self.updates % self.TARGET_EVERY == 0:
            with torch.no_grad():
                for online, target in ((self.actor, self.actor_target),
                                       (self.critic, self.critic_target)):
                    for p, p_t in zip(online.parameters(), target.parameters()):
                        p_t.mul_(self.POLYAK).add_(p, alpha=1 - self.POLYAK)

    def act(self, observation, goal_input):
        torch = self.torch
        with torch.inference_mode():
            return self.actor(self.normalise(torch.cat([observation, goal_input])).unsqueeze(0))[0]


def measure_pytorch(torch, dims, seconds):
    figures, models = {}, {}
    for foreach in (False, True):
        ddpg = models[foreach] = PyTorchDdpg(torch, dims, foreach)
        for _ in range(20):
            ddpg.update()
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            for _ in range(10):
                ddpg.update()
            n += 10
        figures[foreach] = n / (time.perf_counter() - t0)
    foreach = figures[True] > figures[False]
    ddpg = models[foreach]  # inference and the forward pass do not use the optimiser

    observation, goal_input = torch.rand(ddpg.o) * 2 - 1, torch.rand(ddpg.g) * 2 - 1
    sink = 0.0
    for _ in range(1000):
        sink += float(ddpg.act(observation, goal_input)[0])
    acts, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(1000):
            ddpg.act(observation, goal_input)
        acts += 1000
    inference_us = 1e6 * (time.perf_counter() - t0) / acts

    batch = torch.rand(dims["batch"], ddpg.o + ddpg.g) * 2 - 1
    with torch.inference_mode():
        ddpg.actor(batch)
        forwards, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds / 2:
            ddpg.actor(batch)
            forwards += 1
    forward_us = 1e6 * (time.perf_counter() - t0) / forwards
    return {"updates_per_s": max(figures.values()), "adam_foreach": foreach,
            "updates_per_s_foreach_off": figures[False], "updates_per_s_foreach_on": figures[True],
            "inference_us": inference_us, "forward_batch_us": forward_us}


def main():
    parser = argparse.ArgumentParser(
        description="The learner's DDPG update and inference against PyTorch, side by side.")
    parser.add_argument("--learner-bench", default=os.path.join(REPO_ROOT, "build", "bin", "learner_bench"),
                        help="the C++ benchmark (default: build/bin/learner_bench)")
    parser.add_argument("--seconds", type=positive(float), default=5.0,
                        help="measuring time per figure and side (default 5)")
    parser.add_argument("--pairs", type=positive(int), default=3,
                        help="alternating C++ / PyTorch measurements (default 3)")
    args = parser.parse_args()
    try:
        import torch
    except ImportError:
        fail("PyTorch is not installed (Debian 12: apt-get install python3-torch); only this "
             "benchmark needs it")
    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)
    torch.ones(8, 8) @ torch.ones(8, 8)  # loads the BLAS
    blas = loaded_blas()
    print(f"PyTorch {torch.__version__}, {torch.get_num_threads()} thread, BLAS "
          f"{', '.join(blas) or 'none mapped'}; C++: {args.learner_bench}; {args.pairs} pairs of "
          f"{args.seconds:g} s per figure", flush=True)
    if any("/blas/" in path for path in blas):
        print("learner_vs_pytorch: warning: PyTorch runs on the reference BLAS, many times slower "
              "than OpenBLAS; install libopenblas0-pthread for a fair comparison", file=sys.stderr,
              flush=True)

    cpp, py = [], []
    for pair in range(1, args.pairs + 1):
        c = run_learner_bench(args.learner_bench, args.seconds)
        if not py:
            print(f"network: hidden {c['hidden']}, observation {c['observation']}, goal input "
                  f"{c['goal']}, action {c['action']}, batch {c['batch']}, return steps "
                  f"{c['return_steps']}", flush=True)
        cpp.append(c)
        print(f"pair {pair}/{args.pairs} C++:     {c['updates_per_s']:8.1f} updates/s, "
              f"inference {c['inference_us']:6.2f} us, actor forward at batch {c['batch']} "
              f"{c['forward_batch_us']:7.1f} us", flush=True)
        p = measure_pytorch(torch, c, args.seconds)
        py.append(p)
        print(f"pair {pair}/{args.pairs} PyTorch: {p['updates_per_s']:8.1f} updates/s "
              f"(Adam foreach {'on' if p['adam_foreach'] else 'off'}; off "
              f"{p['updates_per_s_foreach_off']:.1f}, on {p['updates_per_s_foreach_on']:.1f}), "
              f"inference {p['inference_us']:6.2f} us, actor forward {p['forward_batch_us']:7.1f} us",
              flush=True)

    def median(rows, key):
        return statistics.median(row[key] for row in rows)

    summary = {"pairs": args.pairs, "seconds": args.seconds, "torch": torch.__version__,
               "blas": blas}
    for key in ("updates_per_s", "inference_us", "forward_batch_us"):
        summary[f"cpp_{key}"] = round(median(cpp, key), 2)
        summary[f"pytorch_{key}"] = round(median(py, key), 2)
    summary["updates_ratio"] = round(summary["cpp_updates_per_s"] / summary["pytorch_updates_per_s"], 2)
    summary["inference_speedup"] = round(summary["pytorch_inference_us"] / summary["cpp_inference_us"], 2)
    summary["forward_batch_speedup"] = round(
        summary["pytorch_forward_batch_us"] / summary["cpp_forward_batch_us"], 2)
    print(f"median: C++ {summary['cpp_updates_per_s']} updates/s, PyTorch "
          f"{summary['pytorch_updates_per_s']}: {summary['updates_ratio']}x; inference "
          f"{summary['cpp_inference_us']} us against {summary['pytorch_inference_us']} us")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
