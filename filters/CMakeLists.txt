# Filter plugins (see the filter-host issue). Empty for now.
