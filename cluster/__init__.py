"""Ray Jobs submission, cluster and KubeRay configurations, runtime_env."""
