"""Compare our Trainer.updateFromBatch with PyTorch over two successive steps.

For each architecture (shared 256 relu Adam, separate 64 tanh RMSprop, hybrid
128/64 relu Adam) and each combination of the initial weights (ours, or
PyTorch's default init), the optimiser's eps (the default, or 1: see
EPS_CASES), normalize_advantage (on/off) and max_grad_norm (one that clips, one
that does not), this script
  1. creates our Trainer through the JS API (run_ours.mjs), loading PyTorch's
     initial weights with `.loadWeights` when the case uses them,
  2. loads the Trainer's `.weights()` (PyTorch state_dict layout) into the
     tutorial's PyTorch class, checking they are bit for bit the ones given,
  3. applies two optimiser steps on two random batches on both sides: the
     tutorial's loss (L = L_pi + c1 MSE(V, R) - c2 H), clip_grad_norm_, and
     torch.optim.Adam / RMSprop,
  4. compares the metrics (policy_loss, value_loss, entropy, grad_norm,
     total_loss) and every weight after each step.

A developer tool, not part of `make test`: it needs torch (see README.md).
Exits 1 when a difference exceeds the tolerance.
"""

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
from torch.distributions import Categorical

HERE = Path(__file__).resolve().parent
STATE_DIM, ACTION_DIM = 4, 2
BATCH = 40
METRICS = ["policy_loss", "value_loss", "entropy", "grad_norm", "total_loss"]
# The summary's relative differences leave out metrics smaller than this: with
# normalised advantages the policy loss at init is ~1e-5, a sum that cancels,
# and only its absolute difference means anything.
REL_FLOOR = 1e-2
# Clips: every random batch here has a gradient norm well above it.
CLIPPING_NORM = 0.5
# Does not clip: far above any gradient norm of these batches (checked per step).
NON_CLIPPING_NORM = 1000.0
ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh}


# The tutorial's three classes (its text, with the activation as a parameter so
# Stable-Baselines3's tanh variant can be checked too).
class SharedActorCritic(nn.Module):
    def __init__(self, state_dim, action_dim, hidden_dim=256, act=nn.ReLU):
        super().__init__()
        self.shared = nn.Sequential(
            nn.Linear(state_dim, hidden_dim), act(), nn.Linear(hidden_dim, hidden_dim), act()
        )
        self.actor_head = nn.Linear(hidden_dim, action_dim)
        self.critic_head = nn.Linear(hidden_dim, 1)

    def forward(self, state):
        features = self.shared(state)
        return Categorical(logits=self.actor_head(features)), self.critic_head(features)


class SeparateActorCritic(nn.Module):
    def __init__(self, state_dim, action_dim, hidden_dim=256, act=nn.ReLU):
        super().__init__()
        self.actor = nn.Sequential(
            nn.Linear(state_dim, hidden_dim), act(),
            nn.Linear(hidden_dim, hidden_dim), act(),
            nn.Linear(hidden_dim, action_dim),
        )
        self.critic = nn.Sequential(
            nn.Linear(state_dim, hidden_dim), act(),
            nn.Linear(hidden_dim, hidden_dim), act(),
            nn.Linear(hidden_dim, 1),
        )

    def forward(self, state):
        return Categorical(logits=self.actor(state)), self.critic(state)


class HybridActorCritic(nn.Module):
    def __init__(self, state_dim, action_dim, shared_dim=128, separate_dim=64, act=nn.ReLU):
        super().__init__()
        self.shared_encoder = nn.Sequential(nn.Linear(state_dim, shared_dim), act())
        self.actor_layers = nn.Sequential(
            nn.Linear(shared_dim, separate_dim), act(), nn.Linear(separate_dim, action_dim)
        )
        self.critic_layers = nn.Sequential(
            nn.Linear(shared_dim, separate_dim), act(), nn.Linear(separate_dim, 1)
        )

    def forward(self, state):
        shared_features = self.shared_encoder(state)
        return Categorical(logits=self.actor_layers(shared_features)), self.critic_layers(shared_features)


ARCHITECTURES = {
    "shared": dict(
        config=dict(architecture="shared", hidden_dim=256, activation="relu", optimizer="adam", lr=3e-4),
        build=lambda c: SharedActorCritic(STATE_DIM, ACTION_DIM, c["hidden_dim"], ACTIVATIONS[c["activation"]]),
    ),
    "separate": dict(
        config=dict(architecture="separate", hidden_dim=64, activation="tanh", optimizer="rmsprop", lr=7e-4),
        build=lambda c: SeparateActorCritic(STATE_DIM, ACTION_DIM, c["hidden_dim"], ACTIVATIONS[c["activation"]]),
    ),
    "hybrid": dict(
        config=dict(architecture="hybrid", shared_dim=128, separate_dim=64, activation="relu", optimizer="adam", lr=3e-4),
        build=lambda c: HybridActorCritic(
            STATE_DIM, ACTION_DIM, c["shared_dim"], c["separate_dim"], ACTIVATIONS[c["activation"]]
        ),
    ),
}

# Keys every case sets explicitly, so a change of our defaults cannot change the check.
COMMON = dict(value_coef=0.5, entropy_coef=0.01, rmsprop_alpha=0.99)
# Adam's and RMSprop's steps hardly depend on the gradient's size: with the
# default eps the first step is about lr·sign(g), and scaling a tensor's
# gradient (or all of them, as clipping does) changes nothing. With eps = 1
# the step is about lr·g, so comparing the weights compares the gradients
# themselves, clipping coefficient included.
EPS_CASES = {
    "default": dict(adam_eps=1e-8, rmsprop_eps=1e-5),
    "1": dict(adam_eps=1.0, rmsprop_eps=1.0),
}
# With eps = 1 each tensor's step must match PyTorch's to this fraction of its
# largest element (measured: below 2e-5). With the default eps it is only
# reported: where |g| is near eps the step is lr·g/(|g| + eps), and a gradient
# that is a cancelling sum of ~1e-8 carries f32 rounding of a few per cent.
STEP_TOL = 1e-3


def random_batch(rng, returns_mean, returns_std):
    """B transitions shaped like CartPole's: float32 obs, actions 0/1, advantages, returns."""
    obs = rng.normal(size=(BATCH, STATE_DIM)) * np.array([1.0, 1.5, 0.1, 1.5])
    return dict(
        obs=obs.astype(np.float32),
        actions=rng.integers(0, ACTION_DIM, size=BATCH),
        advantages=(rng.normal(size=BATCH) * 2.0 + 0.3).astype(np.float32),
        returns=(rng.normal(size=BATCH) * returns_std + returns_mean).astype(np.float32),
    )


def run_ours(config, batches, weights):
    spec = dict(
        config=config,
        **({} if weights is None else dict(weights=weights)),
        batches=[
            dict(
                obs=b["obs"].reshape(-1).tolist(),
                actions=b["actions"].tolist(),
                advantages=b["advantages"].tolist(),
                returns=b["returns"].tolist(),
            )
            for b in batches
        ],
    )
    out = subprocess.run(
        ["node", str(HERE / "run_ours.mjs")], input=json.dumps(spec), capture_output=True, text=True
    )
    if out.returncode != 0:
        sys.exit(f"run_ours.mjs failed:\n{out.stderr}")
    return json.loads(out.stdout)


def state_dict_to_json(net):
    """Python floats print as the shortest decimal of the exact f32 value, so the JSON is exact."""
    return json.dumps(
        {k: dict(shape=list(v.shape), data=v.reshape(-1).tolist()) for k, v in net.state_dict().items()}
    )


def state_dict_from_json(text):
    return {
        k: torch.tensor(v["data"], dtype=torch.float32).reshape(v["shape"]) for k, v in json.loads(text).items()
    }


def torch_step(net, optimizer, batch, config):
    """One update with the tutorial's loss; the metrics as the tutorial names them."""
    obs = torch.from_numpy(batch["obs"])
    actions = torch.from_numpy(batch["actions"])
    advantages = torch.from_numpy(batch["advantages"])
    returns = torch.from_numpy(batch["returns"])
    dist, values = net(obs)
    values = values.squeeze(-1)
    log_probs = dist.log_prob(actions)
    entropy = dist.entropy()
    if config["normalize_advantage"]:
        advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
    policy_loss = -(log_probs * advantages.detach()).mean()
    value_loss = F.mse_loss(values, returns.detach())
    entropy_loss = -entropy.mean()
    total_loss = policy_loss + config["value_coef"] * value_loss + config["entropy_coef"] * entropy_loss
    optimizer.zero_grad()
    total_loss.backward()
    grad_norm = nn.utils.clip_grad_norm_(net.parameters(), config["max_grad_norm"])
    optimizer.step()
    return dict(
        policy_loss=policy_loss.item(),
        value_loss=value_loss.item(),
        entropy=-entropy_loss.item(),
        grad_norm=grad_norm.item(),
        total_loss=total_loss.item(),
    )


def make_optimizer(net, config):
    if config["optimizer"] == "adam":
        return torch.optim.Adam(net.parameters(), lr=config["lr"], eps=config["adam_eps"])
    return torch.optim.RMSprop(net.parameters(), lr=config["lr"], alpha=config["rmsprop_alpha"], eps=config["rmsprop_eps"])


def rel(diff, ref):
    return diff / max(abs(ref), 1e-30)


def compare_step(ours_metrics, torch_metrics, ours_w, torch_w, before_w, tol):
    """Differences of one step, and the names of whatever exceeds `tol`
    (relative, or absolute where the reference is below 1)."""
    report, failures = {}, []
    for name in METRICS:
        a, b = ours_metrics[name], torch_metrics[name]
        d = abs(a - b)
        report[name] = (d, rel(d, b), b)
        if d > tol * max(1.0, abs(b)):
            failures.append(f"{name}: ours {a!r}, torch {b!r}")
    w_abs, step_rel, worst = 0.0, 0.0, None
    for name, tw in torch_w.items():
        ow = ours_w[name]
        diff = (ow - tw).abs()
        d = diff.max().item()
        # The error as a fraction of the step PyTorch took on this tensor: the
        # weights are O(1) and the step O(lr), so this is the sharp measure.
        # Two ulps of each weight are allowed for: adding a step to a weight
        # rounds, however exact the step.
        ulps = torch.from_numpy(np.spacing(np.abs(tw.numpy()))) * 2
        scale = (tw - before_w[name]).abs().max().item()
        r = rel((diff - ulps).clamp(min=0).max().item(), scale)
        if d > w_abs:
            w_abs = d
        if r > step_rel:
            step_rel, worst = r, name
        if d > tol * max(1.0, tw.abs().max().item()):
            failures.append(f"weights {name}: max abs diff {d:.3g}")
    report["weights"] = (w_abs, None)
    report["weight_step"] = (step_rel, worst)
    return report, failures


def check_case(arch, init, eps, normalize_advantage, max_grad_norm, seed, tol):
    spec = ARCHITECTURES[arch]
    config = dict(
        spec["config"], **COMMON, **EPS_CASES[eps],
        normalize_advantage=normalize_advantage, max_grad_norm=max_grad_norm, seed=seed,
    )
    rng = np.random.default_rng([seed, int(normalize_advantage), int(max_grad_norm * 10)])
    # Returns far from V make the value loss dominate and the gradient clip;
    # returns near V leave the policy and entropy terms a visible share of it.
    batches = [random_batch(rng, 10.0, 5.0), random_batch(rng, 1.0, 2.0)]
    torch.manual_seed(seed)
    net = spec["build"](config)
    given = state_dict_to_json(net) if init == "torch" else None
    ours = run_ours(config, batches, given)
    failures = []
    if given is not None:
        expected, got = state_dict_from_json(given), state_dict_from_json(ours["initial"])
        if any(not torch.equal(expected[k], got[k]) for k in expected):
            failures.append("loadWeights then weights() does not give back the same bits")
    net.load_state_dict(state_dict_from_json(ours["initial"]), strict=True)
    optimizer = make_optimizer(net, config)
    results = []
    for i, (batch, step) in enumerate(zip(batches, ours["steps"]), 1):
        before = {k: v.detach().clone() for k, v in net.state_dict().items()}
        torch_metrics = torch_step(net, optimizer, batch, config)
        clipped = torch_metrics["grad_norm"] > max_grad_norm
        if clipped != (max_grad_norm == CLIPPING_NORM):
            failures.append(f"step {i}: grad_norm {torch_metrics['grad_norm']:.3g} does not exercise the intended clipping case")
        report, step_failures = compare_step(
            step["metrics"], torch_metrics, state_dict_from_json(step["weights"]), net.state_dict(), before, tol
        )
        if eps == "1" and report["weight_step"][0] > STEP_TOL:
            step_failures.append(
                f"step of {report['weight_step'][1]} differs by {report['weight_step'][0]:.3g} of its size"
            )
        results.append((report, clipped))
        failures += [f"step {i}: {f}" for f in step_failures]
    return results, failures


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=7, help="seed of our Trainer (its initial weights)")
    parser.add_argument("--tol", type=float, default=1e-5, help="relative tolerance (absolute below 1)")
    parser.add_argument("--verbose", action="store_true", help="one line per case and step")
    args = parser.parse_args()
    # One thread: PyTorch's own results then do not depend on the machine's core count.
    torch.set_num_threads(1)

    all_failures = []
    summary = {}
    print(f"torch {torch.__version__}, seed {args.seed}, tolerance {args.tol:g}")
    if args.verbose:
        print("max |ours - torch| per step (relative in brackets); "
              "weight_step = max (weight diff - 2 ulps) / max |PyTorch's step| of that tensor")
    cases = [
        (arch, init, eps, normalize_advantage, max_grad_norm)
        for arch in ARCHITECTURES
        for init in ("ours", "torch")
        for eps in EPS_CASES
        for normalize_advantage in (True, False)
        for max_grad_norm in (CLIPPING_NORM, NON_CLIPPING_NORM)
    ]
    for arch, init, eps, normalize_advantage, max_grad_norm in cases:
        results, failures = check_case(arch, init, eps, normalize_advantage, max_grad_norm, args.seed, args.tol)
        label = f"{arch:8s} init={init:5s} eps={eps:7s} norm_adv={str(normalize_advantage):5s} max_grad_norm={max_grad_norm:g}"
        for i, (report, clipped) in enumerate(results, 1):
            cells = [f"{m} {report[m][0]:.1e} ({report[m][1]:.1e})" for m in METRICS]
            cells.append(f"weights {report['weights'][0]:.1e}")
            cells.append(f"weight_step {report['weight_step'][0]:.1e}")
            if args.verbose:
                print(f"{label} step {i}{' clipped' if clipped else '        '}: " + ", ".join(cells))
            worst = summary.setdefault((arch, i), [0.0] * 5)
            for j, v in [
                (0, max(report[m][0] for m in METRICS)),
                (1, max(report[m][1] for m in METRICS if abs(report[m][2]) >= REL_FLOOR)),
                (2, report["weights"][0]),
                (3 if eps == "default" else 4, report["weight_step"][0]),
            ]:
                worst[j] = max(worst[j], v)
        all_failures += [f"{label}: {f}" for f in failures]
    print(f"\nworst over the {len(cases) // len(ARCHITECTURES)} cases of each architecture:")
    print(f"  metric rel: of metrics of size >= {REL_FLOOR:g}; weight_step: max (weight diff - 2 ulps) "
          "as a fraction of the largest step PyTorch took on that tensor, per eps")
    print(f"  {'':15s} {'metric abs':>10s} {'metric rel':>10s} {'weight abs':>10s} "
          f"{'step eps=def':>12s} {'step eps=1':>10s}")
    for (arch, i), w in summary.items():
        print(f"  {arch:8s} step {i} {w[0]:10.1e} {w[1]:10.1e} {w[2]:10.1e} {w[3]:12.1e} {w[4]:10.1e}")
    if all_failures:
        print("\nFAILED:\n  " + "\n  ".join(all_failures))
        sys.exit(1)
    print("\nall within tolerance")


if __name__ == "__main__":
    main()
