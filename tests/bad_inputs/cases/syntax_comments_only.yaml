# expect-rc: 2
# expect: syntax_comments_only.yaml
# expect: expected a YAML map
# cmd: check
# nothing but comments
