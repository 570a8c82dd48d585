#!/usr/bin/env bash
# The search that found `critic-too-fast`: settings of the critic's side on
# top of `fast`, each judged by the preset's own criterion in failure_modes
# (explained variance averaged over 20,000–50,000 steps ≥ 0.5, entropy ≥ 0.6
# for the first 50,000 steps, 100-episode mean < 100 at 50,000) on seeds 0, 1
# and 42. Writes bench/critic_too_fast.md (run by `make bench`).
set -euo pipefail

SEEDS=0,1,42
OUT=bench/critic_too_fast.md
cargo build --release --quiet --bin failure_modes
RUNNER="${CARGO_TARGET_DIR:-target}/release/failure_modes"

# Each line: the overrides of `critic-too-fast` for one setting. `value_coef
# 0.25` is `fast`'s own weight, so those rows change only the critic's
# learning rate and steps.
GRID=()
for lr in 0.0001 0.001 0.01 0.03 0.1 0.3; do
  for k in 1 5 20; do GRID+=("--value_coef 0.25 --critic_lr $lr --critic_updates $k"); done
done
for c1 in 1 16 256 1024 2048 4096 10000 65536; do GRID+=("--value_coef $c1"); done
GRID+=("--value_coef 10000 --critic_lr 0.0003" "--value_coef 10000 --critic_lr 0.01")

{
  cat <<'EOF'
# How `critic-too-fast` was found

Written by `make bench` (`scripts/critic_too_fast_search.sh`): each row is
`failure_modes --presets critic-too-fast --seeds 0,1,42 <overrides>`, so the
columns are that preset's criterion. `critic-too-fast` is `fast` with c1
(`value_coef`) 10,000, and the rows with `value_coef 0.25` are `fast`
itself with only the critic's learning rate and critic steps changed. A cell
reads: explained variance averaged over 20,000–50,000 steps / lowest entropy
in the first 50,000 steps / 100-episode mean at 50,000 steps.

Why the critic's learning rate cannot do it: `fast` has separate networks,
so the actor's step does not depend on `critic_lr`, and the actor learns
from whatever advantages the critic gives it: with no entropy bonus its
entropy falls below 0.6 within the first 50,000 steps in every such row.
Advantages are not normalised in `fast`, but RMSprop divides each gradient
by its running size, so a critic that leaves small advantages does not slow
the actor either. A critic fast enough to be unstable (0.01 with several
steps, 0.03 and up) mostly no longer explains the returns at all. There is
no key for the critic's width alone (`hidden_dim` sizes both networks), and
`gae_lambda` and `n_steps` shape the actor's advantages as much as the
critic's targets, so they are not the critic's side.

What does it: with `critic_updates` 1 both networks take one step on
L_π + c1·L_V whose gradient is clipped to a norm of 0.25 as one vector.
Raising c1 grows only the critic's part of that gradient; RMSprop rescales
the critic's clipped gradient to full-size steps, but the actor's, scaled
down with it, falls below RMSprop's ε (1e-5) and its steps vanish. From
c1 4,096 the actor stays random; at c1 10,000 with the critic at 3e-4 the
critic itself learns too slowly to explain the returns, which shows that the
critic's steps, not c1 alone, make the symptom.

c1 weighs only the critic's loss, and neither the actor's settings (`lr`,
`actor_lr`) nor the clipping norm differ from `fast`; but it acts through the
step the two networks share, so the actor is starved rather than outpaced:
the critic's own steps are no larger than in `fast`, but it takes all of
each update.

| overrides of `critic-too-fast` | seed 0 | seed 1 | seed 42 | seeds met |
|---|---|---|---|---:|
EOF
  for overrides in "${GRID[@]}"; do
    # shellcheck disable=SC2086 # the overrides are separate flags
    report=$("$RUNNER" --presets critic-too-fast --seeds "$SEEDS" --threads 2 --out /dev/null $overrides 2>/dev/null)
    # The per-seed rows: | seed | ev | entropy | mean | met |
    cells=$(awk -F' *\\| *' '/^\| (0|1|42) \|/ { printf "| %s / %s / %s%s ", $3, $4, $5, ($6 == "yes" ? " ✓" : "") }' <<<"$report")
    met=$(grep -c '^| [0-9]* |.*| yes |$' <<<"$report" || true)
    echo "| \`${overrides//--/}\` ${cells}| ${met}/3 |"
  done
} >"$OUT"
echo "wrote $OUT"
