# A GitHub Actions workflow (copy to .github/workflows/vbi-study.yml): runs a vbi study in
# a Debian 12 container, publishes the report, the stills and the animation as artifacts,
# and fails on a visual regression or on a comfort verdict that got worse against the
# results of the last successful run on the main branch. See docs/ci.md.
name: vbi study
on:
  push:
    branches: [main]
  pull_request:
jobs:
  study:
    runs-on: ubuntu-latest
    container: debian:12
    env:
      SCENE: scenes/shenyang-arch/study.toml
      REALISATIONS: "2"
    steps:
      - name: Tools for checkout and for fetching the reference results
        run: apt-get update && apt-get install -y --no-install-recommends git ca-certificates gh python3
      - uses: actions/checkout@v4
      - name: Build vbi (scripts/install-deps.sh installs the Debian packages)
        run: |
          bash scripts/install-deps.sh
          cmake --preset release
          cmake --build --preset release --target vbi -j "$(nproc)"
      - name: Run the study (numbers, frames, stills, animation, report)
        run: ./build/release/src/cli/vbi run "$SCENE" --out out --realisations "$REALISATIONS"
      - name: Publish the report, stills and animation
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: vbi-results
          path: |
            out/report.html
            out/summary.json
            out/stills/
            out/animation/
            out/frames/
          if-no-files-found: error
      - name: Fetch the reference results (last successful run on main)
        id: reference
        env:
          GH_TOKEN: ${{ github.token }}
        run: |
          git config --global --add safe.directory "$GITHUB_WORKSPACE"
          run_id=$(gh run list --workflow vbi-study.yml --branch main --status success \
                     --limit 1 --json databaseId --jq '.[0].databaseId')
          if [ -z "$run_id" ]; then echo "no reference run yet"; exit 0; fi
          gh run download "$run_id" --name vbi-results --dir reference
          echo "found=yes" >> "$GITHUB_OUTPUT"
      - name: Visual regression (vbi compare exits 1 over tolerance)
        if: steps.reference.outputs.found == 'yes'
        run: ./build/release/src/cli/vbi compare reference out --out compare
      - name: Comfort verdicts no worse than the reference
        if: steps.reference.outputs.found == 'yes'
        run: python3 docs/examples/check-comfort.py reference/summary.json out/summary.json
      - name: Publish the comparison
        if: always() && steps.reference.outputs.found == 'yes'
        uses: actions/upload-artifact@v4
        with:
          name: vbi-compare
          path: compare/
          if-no-files-found: ignore
