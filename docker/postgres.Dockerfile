# postgres.Dockerfile: PostgreSQL 15 + PostGIS 3 on Debian 12 for gyrorts (no registry image assumed).
#   docker build -f docker/postgres.Dockerfile -t gyrorts-pg docker
# The cluster is created on first start in /var/lib/postgresql/data (a volume) by pg-entrypoint:
# database "gyrorts" with the postgis extension. Auth: trust, or scram-sha-256 when
# POSTGRES_PASSWORD is set (always set it off a single machine). Port: PGPORT (default 5432);
# listen address: GYRORTS_PG_LISTEN (default *; the tests use 127.0.0.1 on the host network).
ARG BASE=debian:bookworm
FROM ${BASE}
RUN mkdir -p /etc/postgresql-common/createcluster.d \
 && echo 'create_main_cluster = false' >/etc/postgresql-common/createcluster.d/gyrorts.conf \
 && apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      postgresql-15 postgresql-15-postgis-3 \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
 && mkdir -p /var/lib/postgresql/data /var/run/postgresql \
 && chown -R postgres:postgres /var/lib/postgresql /var/run/postgresql
COPY pg-entrypoint /usr/local/bin/pg-entrypoint
ENV PATH=/usr/lib/postgresql/15/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    PGDATA=/var/lib/postgresql/data \
    PGPORT=5432
VOLUME ["/var/lib/postgresql/data"]
USER postgres
EXPOSE 5432
# Fast shutdown: SIGTERM would wait for the service's connections to close.
STOPSIGNAL SIGINT
HEALTHCHECK --interval=10s --timeout=5s --start-period=30s --retries=3 \
  CMD ["sh", "-c", "pg_isready -q -h 127.0.0.1 -p \"$PGPORT\" -d gyrorts"]
ENTRYPOINT ["/usr/local/bin/pg-entrypoint"]
