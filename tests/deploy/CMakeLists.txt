# Deployment tests: replicas behind one round-robin client, container and manifest checks.
