# The ftmd HTTP service as a container image.
#
#   docker build -t ftmd .
#   docker run --rm -p 8080:8080 ftmd        # then http://127.0.0.1:8080/
#
# Two stages: the build stage compiles with the project's Makefile from
# Debian's -dev packages (the steps are scripts/docker-build, which CI runs
# without Docker: tests/docker/run.sh); the runtime stage has only the shared
# libraries the programs load, and runs as an unprivileged user.

FROM debian:bookworm AS build
WORKDIR /src
# The packages first, so that their layer survives source changes.
COPY scripts/install-deps scripts/docker-build scripts/
RUN scripts/docker-build deps
COPY . .
RUN scripts/docker-build install /out

FROM debian:bookworm-slim
# The shared libraries ftmd-server and ftmd link (libc aside; zlib1g for
# the server's gzip).
RUN apt-get update \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        libmicrohttpd12 libjansson4 libnlopt0 zlib1g \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /out/usr/bin/ /usr/bin/
COPY --from=build /out/usr/share/man/ /usr/share/man/
RUN groupadd --gid 10001 ftmd \
    && useradd --uid 10001 --gid ftmd --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin ftmd
# Numeric, so that Kubernetes' runAsNonRoot can check it.
USER 10001:10001
# FTMD_PORT is read by the server and by the health check alike.
ENV FTMD_PORT=8080
EXPOSE 8080
# slim has no curl: bash's /dev/tcp sends the request, the status line is
# checked.  /healthz answers 200 as long as the process serves HTTP.
HEALTHCHECK --interval=30s --timeout=5s --start-period=5s --retries=3 \
    CMD bash -c 'exec 3<>"/dev/tcp/127.0.0.1/${FTMD_PORT:-8080}" && printf "GET /healthz HTTP/1.0\r\n\r\n" >&3 && read -r _ status _ <&3 && [ "$status" = 200 ]'
# Inside a container the service must listen on every interface.
CMD ["ftmd-server", "--bind", "0.0.0.0"]
