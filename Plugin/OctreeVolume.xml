<ServerManagerConfiguration>
  <!-- Proxies (the volume representation, the mapper's properties) go here. -->
</ServerManagerConfiguration>
