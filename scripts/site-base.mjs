// The site's base path: './' by default (the build then works from any path of any host), or
// GLIMPSE_BASE, an absolute path such as /glimpse/ (a GitHub Pages project site). A wrong one
// would build a site whose every asset 404s, so it is refused with the reason.
export function siteBase(env) {
  if (env === undefined || env === '') return './';
  if (!/^\/([A-Za-z0-9._~-]+\/)*$/.test(env)) {
    throw new Error(`GLIMPSE_BASE must be an absolute path that starts and ends with "/" (such as /glimpse/), not ${JSON.stringify(env)}`);
  }
  return env;
}
