// The Content-Security-Policy the production site carries. One copy, shared by the browser tests'
// server (tests/e2e/global-setup.ts) and the browser benchmark (bench/browser-bench.mjs), so both
// measure the site under the policy it ships with.
export const CSP = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "style-src 'self'",
  "font-src 'self'",
  "img-src 'self' data:",
  "connect-src 'self'",
  // the rollout workers are bundled files under the site's own origin: no blob: needed
  "worker-src 'self'",
  "object-src 'none'",
  "base-uri 'self'",
].join('; ');
