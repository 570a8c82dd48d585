// Discounted returns for the value-vs-return scatter, from the episodes the
// trainer hands over with takeEpisodes().

// G_t = r_t + gamma * G_{t+1}, with G = 0 after the last step: the return
// actually obtained. For an episode cut by the time limit it is censored (the
// true return would have gone on), which is why the scatter marks those apart.
export function discountedReturns(rewards, gamma, out = new Float64Array(rewards.length)) {
  let g = 0;
  for (let t = rewards.length - 1; t >= 0; t--) {
    g = rewards[t] + gamma * g;
    out[t] = g;
  }
  return out;
}

// Columns of one scatter row.
export const SCATTER_WIDTH = 4;
export const SCATTER_RETURN = 0;
export const SCATTER_VALUE = 1;
export const SCATTER_TRUNCATED = 2;
export const SCATTER_EPISODE = 3;

// Flat Float32Array of rows [G_t, V(s_t), truncated, episode number] for the
// steps of every episode in `episodes` (takeEpisodes() shape); episodes are
// numbered from firstEpisode on, in finishing order. A long episode gives at
// most perEpisode evenly spaced steps, always including its last, so the
// scatter's ~2000 points span many episodes rather than four 500-step ones.
export function scatterRows(episodes, gamma, firstEpisode, perEpisode = 100) {
  const { values, rewards, lengths, truncated } = episodes;
  const total = lengths.reduce((sum, len) => sum + len, 0);
  if (total !== values.length || values.length !== rewards.length) {
    throw new Error(`takeEpisodes: lengths add up to ${total} but values has ${values.length} and rewards ${rewards.length} entries`);
  }
  const rows = [];
  let offset = 0;
  for (let k = 0; k < lengths.length; k++) {
    const len = lengths[k];
    const g = discountedReturns(rewards.subarray(offset, offset + len), gamma);
    const stride = Math.ceil(len / perEpisode);
    const kept = [];
    for (let t = len - 1; t >= 0; t -= stride) kept.push(t);
    for (const t of kept.reverse()) rows.push(g[t], values[offset + t], truncated[k], firstEpisode + k);
    offset += len;
  }
  return Float32Array.from(rows);
}

// Each episode's undiscounted reward: what the reward chart plots.
export function episodeRewards(episodes) {
  const out = new Float64Array(episodes.lengths.length);
  let offset = 0;
  for (let k = 0; k < out.length; k++) {
    let sum = 0;
    for (let t = offset; t < offset + episodes.lengths[k]; t++) sum += episodes.rewards[t];
    out[k] = sum;
    offset += episodes.lengths[k];
  }
  return out;
}
