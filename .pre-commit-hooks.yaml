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
