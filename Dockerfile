# syntax=docker/dockerfile:1
# The CPU image: rollwright, Chromium and a non-root user. The Ray head and the browser workers run it
# (deploy/kuberay/, deploy/ray-cluster.aws.yaml); GPU nodes run Dockerfile.gpu instead.
#
#   docker build -t rollwright:0.1.0 .
#   docker run --rm --shm-size=1g rollwright:0.1.0 rollwright demo --no-train
#
# Chromium comes from Debian (as `make setup` installs it), never a browser download of Playwright's;
# torch is the CPU wheel (the image has no GPU to use).
FROM python:3.11-slim-bookworm

ENV PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    ROLLWRIGHT_CHROMIUM=/usr/bin/chromium \
    RAY_USAGE_STATS_ENABLED=0

# chromium: the browser pools (chromium-headless-shell: what they launch headless, webenv.find_chromium); fonts: pages render text as on a desktop; wget: KubeRay's probes call it;
# tini: a pid 1 that reaps Chromium's zombies
RUN apt-get update \
 && apt-get install -y --no-install-recommends chromium chromium-headless-shell fonts-liberation fonts-dejavu-core wget ca-certificates tini \
 && rm -rf /var/lib/apt/lists/*

# uid 1000 named `ray`, as in Ray's own images, so the same pod security settings apply
RUN useradd --create-home --uid 1000 --shell /bin/bash ray \
 && mkdir /opt/rollwright && chown ray:ray /opt/rollwright
WORKDIR /opt/rollwright

# the Ray every pod runs: the manifests' rayVersion and the launcher's nodes name the same one
ARG RAY_VERSION=2.61.0
RUN pip install --extra-index-url https://download.pytorch.org/whl/cpu torch==2.13.0 \
 && pip install "ray[default,train,data]==${RAY_VERSION}"
COPY --chown=ray:ray . .
RUN pip install . && rollwright --help > /dev/null

USER ray
ENTRYPOINT ["tini", "--"]
CMD ["rollwright", "--help"]
