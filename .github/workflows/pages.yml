# Publishes the static site to GitHub Pages on every push to main (or by hand): the same set-up a
# developer runs (scripts/setup.sh: the Rust target, wasm-pack, wasm-bindgen-cli, the npm packages,
# the physics in wasm), then `npm run build` for the project site's sub-path, /<repository>/.
name: pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# one deployment at a time; a newer push does not cancel one already going out
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-node@v4
        with:
          node-version: 20
          cache: npm
      # wasm-pack and wasm-bindgen-cli are cargo installs of a few minutes: keep them between runs
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin
            ~/.cargo/registry
            physics-wasm/target
          key: cargo-${{ runner.os }}-${{ hashFiles('physics-wasm/Cargo.lock') }}
      - name: Set up
        run: bash scripts/setup.sh
      - name: Build
        run: npm run build
        env:
          GLIMPSE_BASE: /${{ github.event.repository.name }}/
      - uses: actions/configure-pages@v5
      - uses: actions/upload-pages-artifact@v3
        with:
          path: dist

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
