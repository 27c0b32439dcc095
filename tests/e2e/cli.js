// Command lines of the Node scripts (bench.mjs, compare.mjs, startup.mjs): util.parseArgs in
// strict mode, so an unknown flag or a flag without its value stops the script with its
// usage instead of passing or turning into NaN, and integer options checked for range.
import { parseArgs } from 'node:util';

/**
 * Parses `process.argv` by `options` (util.parseArgs's, plus `min` for integers given as
 * `{ type: 'string', integer: true, min }`); exits with `usage` and the problem on bad input.
 */
export function commandLine(usage, options) {
  const fail = (message) => {
    console.error(`${message}\n${usage}`);
    process.exit(2);
  };
  let values;
  try {
    values = parseArgs({ options, strict: true, allowPositionals: false }).values;
  } catch (err) {
    fail(err.message);
  }
  for (const [name, option] of Object.entries(options)) {
    if (!option.integer) continue;
    const value = Number(values[name]);
    if (!Number.isInteger(value) || value < option.min) fail(`--${name} must be an integer of at least ${option.min}, not ${values[name]}`);
    values[name] = value;
  }
  return values;
}
