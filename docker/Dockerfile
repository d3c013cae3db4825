# Dockerfile: the gyrorts image (gyrorts serve + gyrorts-sim): Debian 12 build stage, slim runtime stage.
#
# Full build (compiles inside; context = the repository root):
#   docker build -f docker/Dockerfile -t gyrorts .
# Host binaries (no compiling; context = a directory laid out by docker/stage-payload):
#   docker/stage-payload CTX . build/release/app/gyrorts build/release/drivers/sim/gyrorts-sim
#   docker build -f docker/Dockerfile --build-arg BINARIES=prebuilt -t gyrorts CTX
# scripts/container-test does either with podman and a local base image (--build-arg BASE=...).
# Build with `--format docker` under podman: OCI images drop HEALTHCHECK.

ARG BASE=debian:bookworm
# build: compile in the build stage; prebuilt: take the context's binaries (same Debian 12).
ARG BINARIES=build

FROM ${BASE} AS build
# The packages scripts/bootstrap installs (tests/container checks that the two lists agree) but
# those only the host's browser, e2e and container tests and the demo's stream line use, named on the next line:
# host-only packages: chromium fonts-dejavu-core podman runc catatonit debootstrap python3-yaml faketime python3-websocket mosquitto mosquitto-clients openssl gdal-bin geographiclib-tools
ARG BUILD_PACKAGES="build-essential g++ cmake ninja-build pkg-config git ca-certificates \
  clang clang-format libclang-rt-14-dev \
  libboost1.81-dev \
  libeigen3-dev nlohmann-json3-dev libpqxx-dev libpq-dev \
  libproj-dev proj-data proj-bin \
  libmosquitto-dev \
  libgtest-dev libgmock-dev googletest libbenchmark-dev \
  postgresql-15 postgresql-15-postgis-3 postgresql-client-15 \
  curl jq procps iproute2 python3"
ARG JOBS=2
# Extra CMake arguments of the build stage (e.g. -DCMAKE_CXX_FLAGS=...).
ARG CMAKE_ARGS=""
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends ${BUILD_PACKAGES} \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGYRORTS_WERROR=ON \
      -DGYRORTS_BUILD_TESTS=OFF -DGYRORTS_BUILD_BENCHMARKS=OFF ${CMAKE_ARGS} \
 && cmake --build /build --target gyrorts gyrorts-sim --parallel ${JOBS} \
 && /src/docker/stage-payload /out /src /build/app/gyrorts /build/drivers/sim/gyrorts-sim

FROM scratch AS prebuilt
COPY . /out/

FROM ${BINARIES} AS binaries

FROM ${BASE} AS runtime
# Only the runtime libraries: the packages owning the binaries' direct ELF dependencies
# (stage-payload derives them with readelf + ldd + dpkg -S), their own dependencies through apt.
COPY --from=binaries /out/runtime-packages.txt /usr/share/gyrorts-runtime-packages.txt
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      $(cat /usr/share/gyrorts-runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
 && echo 'gyrorts:x:10001:10001:gyrorts service:/var/lib/gyrorts:/usr/sbin/nologin' >>/etc/passwd \
 && echo 'gyrorts:x:10001:' >>/etc/group \
 && mkdir -p /var/lib/gyrorts /etc/gyrorts \
 && chown 10001:10001 /var/lib/gyrorts
COPY --from=binaries /out/opt/gyrorts /opt/gyrorts
# Every library resolves (fails the build otherwise).
RUN ! ldd /opt/gyrorts/bin/gyrorts /opt/gyrorts/bin/gyrorts-sim | grep 'not found' \
 && /opt/gyrorts/bin/gyrorts version \
 && sed 's|"journal_dir": "../.local/journal"|"journal_dir": "/var/lib/gyrorts/.local/journal"|' \
      /opt/gyrorts/config/demo-face.json > /etc/gyrorts/gyrorts.json \
 && grep -q '"journal_dir": "/var/lib/gyrorts/.local/journal"' /etc/gyrorts/gyrorts.json

ENV PATH=/opt/gyrorts/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    GYRORTS_MIGRATIONS_DIR=/opt/gyrorts/migrations \
    GYRORTS_DASHBOARD_DIR=/opt/gyrorts/api/dashboard \
    GYRORTS_HEALTH_ADDR=127.0.0.1:8080
# The journal (--journal below, whatever the mounted configuration says) and other state.
WORKDIR /var/lib/gyrorts
VOLUME ["/var/lib/gyrorts"]
USER 10001:10001
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=10s --start-period=20s --retries=3 \
  CMD ["/opt/gyrorts/bin/gyrorts-healthcheck"]
# The service; the simulator is the same image with --entrypoint gyrorts-sim.
ENTRYPOINT ["/opt/gyrorts/bin/gyrorts"]
# All interfaces, so that a published port reaches it; the API then needs tokens (anonymous reads
# are refused beyond loopback unless the configuration allows them there explicitly).
CMD ["serve", "--config", "/etc/gyrorts/gyrorts.json", "--listen", "0.0.0.0:8080", \
     "--journal", "/var/lib/gyrorts/.local/journal"]
