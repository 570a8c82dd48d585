// A question the worker answers the same for the same argument, asked once:
// the form's check of an edit, the comparison's check of the same settings
// and the attributes' check all share one request. The answers of the
// latest `size` arguments are kept; a failed request is asked again.
export function askOnce(ask, size = 32) {
  const answers = new Map();
  return (arg) => {
    const key = JSON.stringify(arg);
    if (!answers.has(key)) {
      if (answers.size >= size) answers.delete(answers.keys().next().value);
      const answer = ask(arg);
      answer.catch(() => answers.delete(key));
      answers.set(key, answer);
    }
    return answers.get(key);
  };
}
