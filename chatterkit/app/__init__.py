"""The chatterkit application: command line, spec files, the analysis pipeline and progress.

The top layer: it imports ``tooling``, ``spindle_dyn`` and ``stability``; nothing imports it.

- :mod:`chatterkit.app.cli`: ``chatterkit report | lobes | campbell | frf | example-spec``;
- :mod:`chatterkit.app.spec`: the TOML spec, validated with messages naming file, key and value;
- :mod:`chatterkit.app.pipeline`: spec -> dynamics -> lobes -> recommendation -> report;
- :mod:`chatterkit.app.progress`: progress lines on stderr.
"""
