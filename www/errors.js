// The errors the component and the element throw: each an Error with a `kind` (ErrorKind in
// video-reflection.d.ts, src/web/errors.rs's ErrorKind), and the text a refusal shows a value as.
// Internal to the package: video-reflection.js re-exports `errorText`, the one part of its API.

/** An Error with a `kind` (ErrorKind in video-reflection.d.ts), as the renderer's own are. */
export function failure(kind, message) {
  const error = new Error(message);
  error.kind = kind;
  return error;
}

/** A bad argument: nothing changed. */
export function inputError(message) {
  return failure('input', message);
}

/** `error` with a `kind`: its own where it has one, else `kind` (a thrown non-object becomes
 * an Error). */
export function withKind(error, kind) {
  if (error !== null && (typeof error === 'object' || typeof error === 'function')) {
    if (typeof error.kind === 'string') return error;
    try {
      error.kind = kind;
      if (error.kind === kind) return error;
    } catch {
      // frozen: wrapped below
    }
  }
  const wrapped = failure(kind, errorText(error));
  wrapped.cause = error;
  return wrapped;
}

/** A Promise rejected with `error`, already handled so that a caller ignoring it (as for
 * setVideo's other failures) gets no unhandled-rejection report; awaiting it still throws. */
export function rejected(error) {
  const promise = Promise.reject(error);
  promise.catch(() => {});
  return promise;
}

/** `value` as an error message shows it. */
export function shown(value) {
  if (typeof value === 'string') return JSON.stringify(value.length > 60 ? `${value.slice(0, 57)}...` : value);
  if (value === null || typeof value !== 'object') return typeof value === 'function' ? 'a function' : String(value);
  if (typeof Node !== 'undefined' && value instanceof Node) return value.nodeType === 1 ? `<${value.localName}>` : value.nodeName;
  if (value?.nodeType === 1 && typeof value.localName === 'string') return `<${value.localName}> of another document`;
  try {
    const json = JSON.stringify(value);
    if (json !== undefined) return json.length > 60 ? `${json.slice(0, 57)}...` : json;
  } catch {
    // cyclic, or a BigInt inside
  }
  return Object.prototype.toString.call(value);
}

/** The message of `err` (any thrown value), with its name where it is not a plain Error. */
export function errorText(err) {
  try {
    if (err instanceof Error) {
      const message = err.message || String(err);
      return err.name && err.name !== 'Error' ? `${err.name}: ${message}` : message;
    }
    return String(err);
  } catch {
    // no string form (Object.create(null)), or a getter that throws
    return Object.prototype.toString.call(err);
  }
}
