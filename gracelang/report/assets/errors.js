// Runs first: every uncaught error, rejected promise, console.error/warn and refused load
// (Content-Security-Policy) is counted into the body's data-errors for headless checks.
(function () {
  "use strict";
  const errors = (window.graceErrors = []);
  function note(message) {
    errors.push(String(message));
    if (document.body) {
      document.body.dataset.errors = String(errors.length);
      document.body.dataset.lastError = String(message);
    }
  }
  window.addEventListener("error", (e) => note(e.message));
  window.addEventListener("unhandledrejection", (e) => note(e.reason));
  document.addEventListener("securitypolicyviolation", (e) => note("refused " + e.blockedURI));
  for (const level of ["error", "warn"]) {
    const original = console[level].bind(console);
    console[level] = (...args) => { note(args.join(" ")); original(...args); };
  }
})();
