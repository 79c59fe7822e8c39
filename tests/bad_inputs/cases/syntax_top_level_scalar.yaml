# expect-rc: 2
# expect: syntax_top_level_scalar.yaml
# expect: expected a YAML map
# cmd: check
just some text
