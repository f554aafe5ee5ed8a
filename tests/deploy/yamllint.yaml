# yamllint settings for deploy/compose.yaml and deploy/k8s (tests/deploy/manifests_test.py).
extends: default
rules:
  document-start: disable
  line-length:
    max: 100
  truthy:
    check-keys: false
  comments:
    min-spaces-from-content: 1
