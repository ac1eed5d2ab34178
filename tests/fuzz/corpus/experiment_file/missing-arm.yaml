arm: no-such-arm.yaml
