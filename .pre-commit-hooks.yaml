# Hooks for pre-commit (https://pre-commit.com). In a project's .pre-commit-config.yaml:
#   - repo: <this repository's URL>
#     rev: <a tag or commit>
#     hooks:
#       - id: rtmschema-check
# Settings come from the project's [tool.rtmschema] or rtmschema.toml, as for a plain run.
- id: rtmschema-check
  name: rtmschema check
  description: Check RTM animations (plain and binarised) against the format and its rules.
  # pre-commit names every staged file: --force-exclude keeps the configured excludes.
  entry: rtmschema check --force-exclude
  language: python
  files: '(?i)\.rtm$'
  types: [file]
- id: rtmschema-addons
  name: rtmschema check (addons)
  description: >-
    Check addon folders as the game reads them: config.cpp (with its includes) and model.cfg
    (rules RTM7xx), and every animation against the skeleton of each class that plays it.
  # The configs are read from the folders, so the hook checks folders, not the files changed;
  # it runs when an animation or a config changes. Give your addons' folder in `args`.
  entry: rtmschema check --force-exclude
  language: python
  files: '(?i)\.(rtm|cpp|hpp|h|hh|inc|cfg|ext)$'
  pass_filenames: false
  args: [.]
