# The memo's example on three containers, one per host of deploy/hosts-example.toml; the service
# names are the hosts' DNS names (docs/deploy.md). Build the image first:
#   docker build -f deploy/container/Containerfile -t avfed .
#   docker compose -f deploy/compose/compose.yaml up --abort-on-container-exit
x-avfed-host: &host
  image: avfed
  networks: [avfed]
  volumes:
    - ../hosts-example.toml:/etc/avfed/hosts.toml:ro
  restart: "no"

services:
  avfed-a:
    <<: *host
    hostname: avfed-a
    command: ["run", "/usr/local/share/avfed/scenarios/tmx3491-example.toml", "--hosts", "/etc/avfed/hosts.toml", "--host", "avfed-a"]
  avfed-b:
    <<: *host
    hostname: avfed-b
    command: ["run", "/usr/local/share/avfed/scenarios/tmx3491-example.toml", "--hosts", "/etc/avfed/hosts.toml", "--host", "avfed-b"]
  avfed-c:
    <<: *host
    hostname: avfed-c
    command: ["run", "/usr/local/share/avfed/scenarios/tmx3491-example.toml", "--hosts", "/etc/avfed/hosts.toml", "--host", "avfed-c"]

networks:
  avfed:
    driver: bridge
