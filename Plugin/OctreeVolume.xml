<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="OctreeVolumeRepresentation"
                         class="vtkOctreeVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation short_help="Image volume drawn by OctreeVolume's CPU ray caster.">
        ParaView's image volume representation with vtkOctreeVolumeMapper: a CPU ray caster that
        leaps over empty space with an octree. It shares the colour map, opacity map, unit
        distance, shading and interpolation of "Volume".
      </Documentation>
      <DoubleVectorProperty name="SampleDistance"
                            command="SetSampleDistance"
                            number_of_elements="1"
                            default_values="1.0">
        <DoubleRangeDomain name="range" min="0.01" max="100" />
        <Documentation>
          Distance between samples of point data along each ray, in units of the smallest voxel
          spacing (0.01 to 100; values outside are clamped). Cell data is integrated exactly and
          ignores it.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CompositingMode"
                         command="SetCompositingMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Front To Back" />
          <Entry value="1" text="Back To Front" />
          <Entry value="2" text="First Hit" />
        </EnumerationDomain>
        <Documentation>
          Front To Back composites towards the far side and stops once opaque enough; Back To
          Front composites from the far intersection towards the eye; First Hit draws the first
          voxel or sample whose opacity reaches First Hit Opacity Threshold, opaque and with its
          true depth (composited across ranks by depth).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreIntegration"
                         command="SetPreIntegration"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Point data: integrate the transfer function exactly between consecutive samples
          (pre-integrated classification) instead of sampling it at each step's middle, so
          sharp steps and narrow peaks of the transfer function need no smaller Sample Distance.
          Off by default: on smooth transfer functions point sampling is as accurate and several
          times faster; turn it on for label maps, narrow peaks and opacity steps. Cell data is
          exact either way.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AdaptiveSteps"
                         command="SetAdaptiveSteps"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Choose the step per block of 8x8x8 voxels. Point sampling (the default): a half or a
          quarter of Sample Distance where the transfer function is steep over the block's values
          and the data crosses them fast (thin shells, tissue edges), Sample Distance elsewhere.
          With Pre Integration: between a quarter and four times Sample Distance, shorter where
          the data curves and the transfer function changes fast over it, longer on smooth
          fields.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="EarlyTerminationOpacity"
                            command="SetEarlyTerminationOpacity"
                            number_of_elements="1"
                            default_values="0.998039"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="1" />
        <Documentation>
          Front To Back rays stop once their opacity reaches this (1 disables early termination).
          The default, 1 - 0.5/255, leaves out less than half an 8-bit level of light; 0.99 is
          faster on dense data but darkens it by up to 2.5/255.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FirstHitOpacityThreshold"
                            command="SetFirstHitOpacityThreshold"
                            number_of_elements="1"
                            default_values="0.0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          First Hit mode: the first voxel or sample whose opacity is at least this (and above 0)
          is the hit.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfThreads"
                         command="SetNumberOfThreads"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024" />
        <Documentation>
          Threads casting rays on each process; 0 uses all that OpenMP offers.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ReplicationGroupSize"
                         command="SetReplicationGroupSize"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="65536" />
        <Documentation>
          MPI ranks per replication group. 1: one piece of the data per rank (ParaView's usual
          data parallelism). K above 1: groups of K ranks each hold one sub-volume and split its
          image, which evens out the work when the visible data sits in a few pieces, at the cost
          of K times the memory. 0: automatic, the ranks given to each sub-volume follow its
          visible content. No effect on one process.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ExactParallelCompositing"
                         command="SetExactParallelCompositing"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          MPI: composite the ranks' pieces of the volume in floating point, after the rest of the
          scene (composited by depth), so that the image does not depend on the number of ranks
          (within 1/255 of one rank). Off: ParaView's IceT blends 8-bit images of the pieces
          (a few 1/255 off, more where rays cross many pieces). No effect on one process, on tile
          displays and in CAVE mode.
        </Documentation>
      </IntVectorProperty>
      <!-- End of OctreeVolumeRepresentation -->
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <Documentation>
        Adds "Octree Volume" to the representation types of image data.
      </Documentation>
      <RepresentationType subproxy="OctreeVolumeRepresentation" text="Octree Volume" />
      <SubProxy>
        <Proxy name="OctreeVolumeRepresentation"
               proxygroup="representations"
               proxyname="OctreeVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Octree Volume">
            <Property name="CompositingMode" />
            <Property name="SampleDistance" />
            <Property name="PreIntegration" />
            <Property name="AdaptiveSteps" />
            <Property name="EarlyTerminationOpacity" />
            <Property name="FirstHitOpacityThreshold" />
            <Property name="NumberOfThreads" />
            <Property name="ReplicationGroupSize" />
            <Property name="ExactParallelCompositing" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="Octree Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="PackVoxelColors"
                 class="vtkPackVoxelColors"
                 label="Pack Voxel Colors">
      <Documentation short_help="Bake a colour map and opacity into packed RGBA voxels.">
        Maps the chosen scalars through a colour map and an opacity function and adds one
        unsigned int array of packed RGBA per voxel (red in the low byte, 0 where the opacity
        is 0), the voxel format "Octree Volume" renders directly with Map Scalars off.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" number_of_components="1" />
        <Documentation>Image data with a one-component scalar array.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars"
                            label="Scalars"
                            command="SetInputArrayToProcess"
                            number_of_elements="5"
                            element_types="0 0 0 0 2"
                            animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The scalars to classify.</Documentation>
      </StringVectorProperty>
      <ProxyProperty name="ColorMap" command="SetColorMap">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables" />
        </ProxyGroupDomain>
        <Documentation>
          The colour map, for example GetColorTransferFunction('RTData') in Python.
        </Documentation>
      </ProxyProperty>
      <ProxyProperty name="OpacityFunction" command="SetOpacityFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions" />
        </ProxyGroupDomain>
        <Documentation>
          The opacity function, for example GetOpacityTransferFunction('RTData'); without one
          every voxel is opaque.
        </Documentation>
      </ProxyProperty>
      <StringVectorProperty name="OutputArrayName"
                            command="SetOutputArrayName"
                            number_of_elements="1"
                            default_values="PackedRGBA">
        <Documentation>Name of the packed array.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ShowInMenu category="Octree Volume" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
