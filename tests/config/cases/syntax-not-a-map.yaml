# Malformed on purpose: the document is a list, not a map of keys.
# Derived from nothing by tests/config/make_cases.py; `mdp validate` must reject it with:
# expect: 4:1: the document must be a map of keys, got a list
- position
- velocity
