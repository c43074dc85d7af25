# Publishes the web build on GitHub Pages: web/build.sh builds the static
# folder (the page, its scripts, the wasm, the bundled probes and the
# service worker that keeps them for offline use), and GitHub's Pages
# actions publish it at https://OWNER.github.io/REPO/ (a sub-path, which
# the page handles like any other). Set Settings → Pages → Source to
# "GitHub Actions" once; then every push to main publishes, and "Run
# workflow" publishes by hand. The tests run in CI (bash .ci/check), not here.
name: Publish on GitHub Pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# One publication at a time; one under way finishes before the next starts.
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - name: Rust with the wasm32 target
        run: |
          rustup toolchain install stable --profile minimal --target wasm32-unknown-unknown
          rustup default stable
      # wasm-bindgen-cli at the Cargo.lock version (web/build.sh installs it
      # when missing) and the cargo registry and build, kept between runs.
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/wasm-bindgen
            ~/.cargo/registry
            target
          key: web-${{ runner.os }}-${{ hashFiles('Cargo.lock') }}
          restore-keys: web-${{ runner.os }}-
      - name: Build the web folder
        run: bash web/build.sh _site
      - uses: actions/configure-pages@v5
      - uses: actions/upload-pages-artifact@v3
        with:
          path: _site

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
