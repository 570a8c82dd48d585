// "Inside one update": the last update's batch as the trainer's lastUpdate()
// gives it, one row per step of one env (or of every env), and the loss
// L = L_π + c1·L_V − c2·H with this update's numbers put in.

import { setText } from '../ui/text.js';
import { fixed, formatNumber } from '../ui/format.js';

// Digits the table prints; the tests read the cells back with them.
export const DIGITS = 3;
const ACTIONS = ['← left', '→ right'];
// Wider than this, the table shows every env at once.
const WIDE_PX = 820;
const COLUMNS = ['env', 't', 's_t = (x, ẋ, θ, θ̇)', 'a_t', 'r_t', 'V(s_t)', 'δ_t', 'Â_t', 'normalised Â_t', 'R_t', 'log π(a_t|s_t)', 'episode end / bootstrap'];

export class UpdateTable {
  // ui: the element's refs (updateEnv, updateHead, updateBody, updateLoss, updateSummary).
  constructor(ui) {
    this.ui = ui;
    this.last = null;
    this.envs = 0;
    this.envChosen = false;
    ui.updateHead.replaceChildren(row('th', COLUMNS));
    ui.updateEnv.addEventListener('change', () => {
      this.envChosen = true;
      if (this.last) this.show(this.last.batch, this.last.config);
    });
  }

  clear() {
    this.last = null;
    this.ui.updateBody.replaceChildren();
    setText(this.ui.updateSummary, 'No update yet: press Step (one update) or Train.');
    setText(this.ui.updateLoss, '');
  }

  // batch: lastUpdate()'s answer (null before the first update); config: the run's.
  show(batch, config) {
    if (!batch) {
      this.clear();
      return;
    }
    this.last = { batch, config };
    const envs = batch.n_envs;
    this.chooseEnvs(envs);
    const choice = this.ui.updateEnv.value;
    const shown = choice === 'all' ? [...Array(envs).keys()] : [Number(choice)];
    // Rows are kept and rewritten in place: a refresh while training costs
    // text changes, not a new table.
    const body = this.ui.updateBody;
    let n = 0;
    for (const e of shown) {
      const samples = envSamples(batch, e);
      for (let t = 0; t < samples.steps; t++) {
        const tr = body.rows[n] ?? body.appendChild(row('td', COLUMNS.map(() => '')));
        fillRow(tr, batch, e, t, samples.index(t));
        n += 1;
      }
    }
    while (body.rows.length > n) body.lastChild.remove();
    setText(this.ui.updateSummary, batchText(batch, config) +
      (config.normalize_advantage ? '; advantages normalised over the batch (mean 0, std 1)' : '; advantages not normalised (normalised Â_t = Â_t)'));
    setText(this.ui.updateLoss, lossText(batch, config));
  }

  // The env menu: every env, and "all"; all by default on a wide screen.
  chooseEnvs(envs) {
    const select = this.ui.updateEnv;
    if (envs !== this.envs) {
      const kept = select.value;
      select.replaceChildren(new Option('all envs', 'all'), ...Array.from({ length: envs }, (_, e) => new Option(`env ${e}`, String(e))));
      select.value = [...select.options].some((o) => o.value === kept) ? kept : '0';
      this.envs = envs;
    }
    if (!this.envChosen) select.value = this.ui.updateBody.closest('details').clientWidth >= WIDE_PX ? 'all' : '0';
  }
}

// Where env e's samples are: step-major (t·n_envs + e) in a rollout; in the
// mc modes its whole episode, after the episodes of the envs before it.
export function envSamples(b, e) {
  if (!b.episode_lengths) return { steps: b.n_steps, index: (t) => t * b.n_envs + e };
  const start = b.episode_lengths.subarray(0, e).reduce((sum, len) => sum + len, 0);
  return { steps: b.episode_lengths[e], index: (t) => start + t };
}

// What the batch is: n_envs × n_steps, or one whole episode per env.
function batchText(b, config) {
  if (!b.episode_lengths) return `${b.n_envs} envs × ${b.n_steps} steps = ${b.n_envs * b.n_steps} samples, γ = ${b.gamma}, λ = ${b.gae_lambda}`;
  const lengths = Array.from(b.episode_lengths);
  const advantage = config.advantage === 'mc' ? 'Â_t = G_t (REINFORCE, no baseline)' : 'Â_t = G_t − V(s_t) (REINFORCE with baseline)';
  return `${b.n_envs} envs × one whole episode each (${Math.min(...lengths)} to ${Math.max(...lengths)} steps) = ` +
    `${b.obs.length / 4} samples, γ = ${b.gamma}; R_t = G_t, the episode's discounted return, and ${advantage}`;
}

function row(tag, cells) {
  const tr = document.createElement('tr');
  for (const text of cells) {
    const cell = document.createElement(tag);
    cell.textContent = text;
    tr.append(cell);
  }
  return tr;
}

// Row tr shows step t of env e, sample i of the batch.
function fillRow(tr, b, e, t, i) {
  const f = (v) => fixed(v, DIGITS);
  const s = Array.from(b.obs.subarray(i * 4, i * 4 + 4), (v) => fixed(v, 2)).join(', ');
  const texts = [String(e), String(t), `(${s})`, ACTIONS[b.actions[i]], f(b.rewards[i]), f(b.values[i]), f(b.deltas[i]),
    f(b.advantages[i]), f(b.normalized_advantages[i]), f(b.returns[i]), f(b.log_probs[i]), endText(b, i, t)];
  texts.forEach((text, k) => setText(tr.cells[k], text));
  tr.dataset.index = String(i);
  tr.classList.toggle('fell', b.terminated[i] === 1);
  tr.classList.toggle('time', b.truncated[i] === 1 && b.terminated[i] !== 1);
  tr.classList.toggle('env-start', t === 0 && e > 0);
}

// How step i's advantage ends: at a fall nothing is bootstrapped; at the
// time limit, or where the rollout stops, V of the next observation is.
// Whole episodes are never bootstrapped.
function endText(b, i, t) {
  if (b.episode_lengths) {
    if (b.terminated[i]) return 'pole fell: the episode ends, G_t = r_t';
    return b.truncated[i] ? 'time limit: the episode ends, G_t = r_t (no bootstrap)' : '';
  }
  if (b.terminated[i]) return 'pole fell: no bootstrap (V(s_{t+1}) taken as 0)';
  if (b.truncated[i]) return `time limit: bootstrapped from V(final obs) = ${fixed(b.next_values[i], DIGITS)}`;
  if (t === b.n_steps - 1) return `rollout ends: bootstrapped from V(s_{t+1}) = ${fixed(b.next_values[i], DIGITS)}`;
  return '';
}

// A loss term as the loss line prints it: 4 decimals, or 3 significant
// digits when it is smaller than that shows (a solved agent's value loss).
export function lossNumber(v) {
  return v !== 0 && Math.abs(v) < 1e-3 ? v.toExponential(2) : fixed(v, 4);
}

// The tutorial's loss with this update's numbers, and what was done with its gradient.
export function lossText({ losses: l, value_step_losses: valueSteps }, config) {
  const f = lossNumber;
  const c2 = l.entropy !== 0 ? -l.entropy_term / l.entropy : 0;
  const lines = [
    `L = L_π + c1·L_V − c2·H = ${f(l.policy_loss)} + ${formatNumber(config.value_coef)} × ${f(l.value_loss)} − ${formatNumber(c2)} × ${f(l.entropy)}` +
      ` = ${f(l.policy_loss)} + ${f(l.value_term)} − ${f(-l.entropy_term)} = ${f(l.total_loss)}`,
    `‖∇L‖ = ${f(l.grad_norm)} before clipping at max_grad_norm = ${formatNumber(config.max_grad_norm)}` +
      (l.clip_coef < 1 ? `: the step was scaled by ${f(l.clip_coef)}.` : ': no clipping needed.'),
  ];
  if (config.advantage === 'mc') {
    lines.push('advantage mc (REINFORCE): the critic is not trained; the step descends L_π − c2·H alone, and c1·L_V is shown, not stepped on.');
  } else if (valueSteps.length > 0) {
    lines.push(`critic_updates = ${valueSteps.length}: ${valueSteps.length} steps on c1·L_V first (their L_V: ${valueSteps.map(f).join(', ')}), then one step on L_π − c2·H.`);
  }
  return lines.join('\n');
}
