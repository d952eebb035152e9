name: bad
case: {suite: ../../../scenarios/regression/ci.yaml, name: wood9-9}
